#include "sipdem/study/study_results.hpp"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "sipdem/study/study_plan.hpp"

namespace sipdem::study {

bool summary_is_complete(const nlohmann::json& s) {
  if (!s.is_object()) return false;
  for (const char* key : {"inputs", "shape", "counts", "stop_reason", "clogged", "voidage_at_opening",
                          "flow_rate_particles_per_second", "flow_rate_kg_per_second_per_metre",
                          "time_to_50_percent", "time_to_90_percent"})
    if (!s.contains(key)) return false;
  const auto& c = s["counts"];
  return c.is_object() && c.contains("inserted") && c.contains("discharged") && c.contains("in_bed") &&
         s["shape"].contains("roundness") && s["voidage_at_opening"].is_number();
}

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

// series.csv as a header and rows; columns are looked up by name, because other outputs
// may add columns.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  explicit Table(const std::string& csv) {
    std::stringstream in(csv);
    std::string line;
    if (std::getline(in, line)) header = split(line);
    while (std::getline(in, line))
      if (!line.empty()) rows.push_back(split(line));
  }
  std::optional<size_t> column(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    return std::nullopt;
  }
};

std::optional<double> number(const std::vector<std::string>& row, size_t i) {
  if (i >= row.size() || row[i].empty()) return std::nullopt;
  try {
    return std::stod(row[i]);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<double> opt(const nlohmann::json& j) {
  return j.is_number() ? std::optional<double>(j.get<double>()) : std::nullopt;
}

}  // namespace

std::optional<double> steady_mean(const std::string& series_csv, const std::string& column, double lo, double hi) {
  const Table t(series_csv);
  const auto c = t.column(column), d = t.column("discharged"), b = t.column("in_bed");
  if (!c || !d || !b) return std::nullopt;
  double sum = 0.0;
  int n = 0;
  for (const auto& row : t.rows) {
    const auto discharged = number(row, *d), in_bed = number(row, *b), v = number(row, *c);
    if (!discharged || !in_bed || !v || *discharged + *in_bed <= 0.0) continue;
    const double f = *discharged / (*discharged + *in_bed);
    if (f >= lo && f <= hi) {
      sum += *v;
      ++n;
    }
  }
  return n > 0 ? std::optional<double>(sum / n) : std::nullopt;
}

std::optional<double> value_at_opening(const std::string& series_csv, const std::string& column) {
  const Table t(series_csv);
  const auto c = t.column(column), p = t.column("phase");
  if (!c || !p) return std::nullopt;
  std::optional<double> last;
  for (const auto& row : t.rows) {
    if (*p < row.size() && row[*p] == "discharge") break;
    last = number(row, *c);
  }
  return last;
}

CaseResult case_result(const std::string& configuration, const std::string& shape, const nlohmann::json& s,
                       const std::string& series_csv) {
  const auto& in = s["inputs"];
  CaseResult r;
  r.configuration = configuration;
  r.shape = shape;
  const auto& kind = in["particles"]["shape"];
  r.sides = kind == "circle" ? 0 : kind == "polygon" ? in["particles"]["sides"].get<int>() : not_regular;
  r.roundness = s["shape"]["roundness"].get<double>();
  r.base_angle = in["hopper"]["base_angle"].get<double>();
  r.orifice = in["hopper"]["orifice"].get<double>();
  r.equivalent_diameter = s["shape"]["equivalent_diameter"].get<double>();
  r.density = in["particles"]["density"].get<double>();
  r.flow_particles = opt(s["flow_rate_particles_per_second"]);
  r.flow_kg = opt(s["flow_rate_kg_per_second_per_metre"]);
  r.t50 = opt(s["time_to_50_percent"]);
  r.t90 = opt(s["time_to_90_percent"]);
  r.clogged = s["clogged"].get<bool>();
  r.voidage_at_opening = s["voidage_at_opening"].get<double>();
  r.voidage_steady = steady_mean(series_csv, "voidage");
  r.orifice_voidage_at_opening = value_at_opening(series_csv, "orifice_voidage");
  r.orifice_voidage_steady = steady_mean(series_csv, "orifice_voidage");
  r.envelope_voidage_at_opening = value_at_opening(series_csv, "envelope_voidage");
  r.envelope_voidage_steady = steady_mean(series_csv, "envelope_voidage");
  r.envelope_orifice_voidage_at_opening = value_at_opening(series_csv, "envelope_orifice_voidage");
  r.envelope_orifice_voidage_steady = steady_mean(series_csv, "envelope_orifice_voidage");
  return r;
}

Stat stat_of(const std::vector<std::optional<double>>& values) {
  Stat st;
  double sum = 0.0;
  for (const auto& v : values)
    if (v) {
      sum += *v;
      ++st.n;
    }
  if (st.n == 0) return st;
  const double mean = sum / st.n;
  st.mean = mean;
  if (st.n >= 2) {
    double ss = 0.0;
    for (const auto& v : values)
      if (v) ss += (*v - mean) * (*v - mean);
    st.sd = std::sqrt(ss / (st.n - 1));
  }
  return st;
}

std::vector<StudyRow> aggregate(const std::vector<CaseResult>& cases) {
  std::vector<StudyRow> rows;
  std::vector<std::vector<const CaseResult*>> groups;
  for (const CaseResult& c : cases) {
    size_t g = 0;
    while (g < rows.size() &&
           !(rows[g].configuration == c.configuration && rows[g].shape == c.shape && rows[g].base_angle == c.base_angle && rows[g].orifice == c.orifice))
      ++g;
    if (g == rows.size()) {
      StudyRow r;
      r.configuration = c.configuration;
      r.shape = c.shape;
      r.sides = c.sides;
      r.roundness = c.roundness;
      r.base_angle = c.base_angle;
      r.orifice = c.orifice;
      r.equivalent_diameter = c.equivalent_diameter;
      r.density = c.density;
      rows.push_back(r);
      groups.emplace_back();
    }
    groups[g].push_back(&c);
  }
  for (size_t g = 0; g < rows.size(); ++g) {
    StudyRow& r = rows[g];
    auto collect = [&](auto field) {
      std::vector<std::optional<double>> v;
      for (const CaseResult* c : groups[g]) v.push_back(field(*c));
      return stat_of(v);
    };
    r.repeats = static_cast<int>(groups[g].size());
    for (const CaseResult* c : groups[g]) r.clogs += c->clogged ? 1 : 0;
    r.flow_particles = collect([](const CaseResult& c) { return c.flow_particles; });
    r.flow_kg = collect([](const CaseResult& c) { return c.flow_kg; });
    r.t50 = collect([](const CaseResult& c) { return c.t50; });
    r.t90 = collect([](const CaseResult& c) { return c.t90; });
    r.voidage_at_opening = collect([](const CaseResult& c) { return std::optional<double>(c.voidage_at_opening); });
    r.voidage_steady = collect([](const CaseResult& c) { return c.voidage_steady; });
    r.orifice_voidage_at_opening = collect([](const CaseResult& c) { return c.orifice_voidage_at_opening; });
    r.orifice_voidage_steady = collect([](const CaseResult& c) { return c.orifice_voidage_steady; });
    r.envelope_voidage_at_opening = collect([](const CaseResult& c) { return c.envelope_voidage_at_opening; });
    r.envelope_voidage_steady = collect([](const CaseResult& c) { return c.envelope_voidage_steady; });
    r.envelope_orifice_voidage_at_opening =
        collect([](const CaseResult& c) { return c.envelope_orifice_voidage_at_opening; });
    r.envelope_orifice_voidage_steady = collect([](const CaseResult& c) { return c.envelope_orifice_voidage_steady; });
  }
  return rows;
}

namespace {

std::string cell(const std::optional<double>& v) { return v ? fmt::format("{:.6g}", *v) : std::string(); }

std::string mean_sd(const Stat& s, const char* spec) {
  if (!s.mean) return "-";
  std::string out = fmt::format(fmt::runtime(spec), *s.mean);
  if (s.sd) out += " ± " + fmt::format(fmt::runtime(spec), *s.sd);
  return out;
}

}  // namespace

std::string summary_csv_header() {
  return "shape,sides,roundness,base_angle,orifice,equivalent_diameter,repeats,"
      "flow_rate_particles_per_second_mean,flow_rate_particles_per_second_sd,"
      "flow_rate_kg_per_second_per_metre_mean,flow_rate_kg_per_second_per_metre_sd,"
      "time_to_50_percent_mean,time_to_90_percent_mean,clogs,"
      "voidage_at_opening_mean,voidage_steady_mean,orifice_voidage_at_opening_mean,orifice_voidage_steady_mean,"
      "envelope_voidage_at_opening_mean,envelope_voidage_steady_mean,envelope_orifice_voidage_at_opening_mean,"
      "envelope_orifice_voidage_steady_mean";
}

std::string summary_csv_cells(const StudyRow& r) {
  return fmt::format("{},{},{:.6g},{:g},{:g},{:.6g},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", r.shape,
                       sides_cell(r.sides), r.roundness, r.base_angle, r.orifice, r.equivalent_diameter, r.repeats,
                       cell(r.flow_particles.mean), cell(r.flow_particles.sd), cell(r.flow_kg.mean),
                       cell(r.flow_kg.sd), cell(r.t50.mean), cell(r.t90.mean), r.clogs,
                       cell(r.voidage_at_opening.mean), cell(r.voidage_steady.mean),
                       cell(r.orifice_voidage_at_opening.mean), cell(r.orifice_voidage_steady.mean),
                       cell(r.envelope_voidage_at_opening.mean), cell(r.envelope_voidage_steady.mean),
                       cell(r.envelope_orifice_voidage_at_opening.mean), cell(r.envelope_orifice_voidage_steady.mean));
}

std::string summary_csv(const std::vector<StudyRow>& rows) {
  std::string out = summary_csv_header() + "\n";
  for (const StudyRow& r : rows) out += summary_csv_cells(r) + "\n";
  return out;
}

std::string summary_markdown(const std::vector<StudyRow>& rows) {
  bool orifice_voidage = false, envelope = false, several_orifices = false;
  for (const StudyRow& r : rows) {
    orifice_voidage |= r.orifice_voidage_steady.mean.has_value() || r.orifice_voidage_at_opening.mean.has_value();
    envelope |= r.envelope_voidage_steady.mean.has_value() || r.envelope_voidage_at_opening.mean.has_value();
    several_orifices |= r.orifice != rows.front().orifice;
  }
  std::string out = "| shape | sides | roundness | base angle (deg) |";
  if (several_orifices) out += " orifice (mm) |";
  out += " repeats | flow rate (particles/s) | flow rate (kg/s/m) | t 50 % (s) | t 90 % (s) | clogs |"
         " voidage at opening (nominal A) | voidage, steady discharge (nominal A) |";
  if (orifice_voidage) out += " orifice voidage at opening (nominal A) | orifice voidage, steady (nominal A) |";
  if (envelope) out += " voidage at opening (envelope) | voidage, steady discharge (envelope) |";
  if (envelope && orifice_voidage) out += " orifice voidage at opening (envelope) | orifice voidage, steady (envelope) |";
  out += "\n|";
  const int columns = 12 + (several_orifices ? 1 : 0) + (orifice_voidage ? 2 : 0) + (envelope ? 2 : 0) +
                      (envelope && orifice_voidage ? 2 : 0);
  for (int i = 0; i < columns; ++i) out += " --- |";
  out += "\n";
  for (const StudyRow& r : rows) {
    out += fmt::format("| {} | {} | {:.3f} | {:g} |", r.shape, sides_cell(r.sides), r.roundness, r.base_angle);
    if (several_orifices) out += fmt::format(" {:g} |", r.orifice * 1e3);
    out += fmt::format(" {} | {} | {} | {} | {} | {} | {} | {} |", r.repeats, mean_sd(r.flow_particles, "{:.1f}"),
                       mean_sd(r.flow_kg, "{:.3g}"), mean_sd(r.t50, "{:.3f}"), mean_sd(r.t90, "{:.3f}"), r.clogs,
                       mean_sd(r.voidage_at_opening, "{:.3f}"), mean_sd(r.voidage_steady, "{:.3f}"));
    if (orifice_voidage)
      out += fmt::format(" {} | {} |", mean_sd(r.orifice_voidage_at_opening, "{:.3f}"),
                         mean_sd(r.orifice_voidage_steady, "{:.3f}"));
    if (envelope)
      out += fmt::format(" {} | {} |", mean_sd(r.envelope_voidage_at_opening, "{:.3f}"),
                         mean_sd(r.envelope_voidage_steady, "{:.3f}"));
    if (envelope && orifice_voidage)
      out += fmt::format(" {} | {} |", mean_sd(r.envelope_orifice_voidage_at_opening, "{:.3f}"),
                         mean_sd(r.envelope_orifice_voidage_steady, "{:.3f}"));
    out += "\n";
  }
  return out;
}

}  // namespace sipdem::study
