"""Bad cases raise CaseError naming file, line and key, as the CLI reports them."""
import pytest

import sipdem
from conftest import CASE


def test_bad_override_names_key():
    with pytest.raises(sipdem.CaseError) as e:
        sipdem.load_case(CASE, overrides={"contact.friction": -1})
    assert e.value.key == "contact.friction" and e.value.file == str(CASE) and e.value.line is None
    assert "contact.friction" in str(e.value)


def test_bad_file_names_file_line_and_key(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text('[particles]\nsides = 6\n\n[hopper]\norifice = -0.02\n')
    with pytest.raises(sipdem.CaseError) as e:
        sipdem.load_case(p)
    assert (e.value.file, e.value.line, e.value.key) == (str(p), 5, "hopper.orifice")


def test_from_dict_validates_like_a_file():
    good = sipdem.Case.from_dict({"particles": {"sides": 6, "count": 50}, "hopper": {"orifice": 0.03}})
    assert good.resolved()["inputs"]["hopper"]["orifice"] == 0.03
    with pytest.raises(sipdem.CaseError) as e:
        sipdem.Case.from_dict({"particles": {"sides": 2}})
    assert e.value.key == "particles.sides"


def test_resolved_gives_reasons(case):
    r = case.resolved()
    assert r["dt"] > 0 and r["dt_reason"].startswith("auto")
    assert r["stiffness"] > 0 and r["stiffness_reason"]
    assert r["dt"] <= r["dt_limits"]["stability_limit"]
