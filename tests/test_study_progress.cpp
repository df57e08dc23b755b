// The study's ETA: run times estimated from the finished jobs most alike, and the queued
// jobs scheduled onto the free slots in order.
#include <gtest/gtest.h>

#include "sipdem/study/study_progress.hpp"

namespace {

using sipdem::study::format_duration;
using sipdem::study::StudyJobKind;
using sipdem::study::StudyProgress;

StudyProgress four_cases(int parallel) {
  return StudyProgress({"circle_s1", "triangle_s1", "triangle_s2", "square_s1"},
                       {{"case", "", "circle"}, {"case", "", "triangle"}, {"case", "", "triangle"}, {"case", "", "square"}},
                       parallel);
}

StudyProgress four_cases_and_a_probe(int parallel) {
  return StudyProgress({"circle_s1", "triangle_s1", "triangle_s2", "square_s1", "probe/triangle"},
                       {{"case", "", "circle"},
                        {"case", "", "triangle"},
                        {"case", "", "triangle"},
                        {"case", "", "square"},
                        {"probe", "", "triangle"}},
                       parallel);
}

TEST(StudyProgress, ExpectsTheRunTimeOfTheMostAlikeFinishedJobs) {
  StudyProgress p = four_cases_and_a_probe(2);
  EXPECT_FALSE(p.expected_duration(2).has_value());  // nothing has finished
  p.started(0, 0.0);
  p.started(1, 0.0);
  p.finished(0, 10.0);
  p.finished(1, 30.0);
  EXPECT_DOUBLE_EQ(*p.expected_duration(2), 30.0);  // the other triangle
  EXPECT_DOUBLE_EQ(*p.expected_duration(3), 20.0);  // no square yet: the cases' mean
  EXPECT_FALSE(p.expected_duration(4).has_value());  // no probe yet: a case says nothing of it
}

// A probe takes a small part of a case's time: until one of each kind has finished there
// is no ETA, and the status says which kind it waits for.
TEST(StudyProgress, NeverEstimatesOneKindFromAnother) {
  StudyProgress p({"probe/triangle", "probe/circle", "triangle_s1"},
                  {{"probe", "", "triangle"}, {"probe", "", "circle"}, {"case", "", "triangle"}}, 1);
  p.started(0, 0.0);
  p.finished(0, 5.0);
  p.started(1, 5.0);
  p.finished(1, 6.0);
  p.started(2, 6.0);
  EXPECT_FALSE(p.expected_duration(2).has_value());
  EXPECT_FALSE(p.eta(7.0).has_value());
  EXPECT_EQ(p.status(7.0), "7s elapsed, 1 running (triangle_s1 1s), ETA after the first case finishes");
}

TEST(StudyProgress, SchedulesTheQueuedJobsOntoTheSlotsAsTheyFree) {
  StudyProgress p = four_cases(2);
  p.started(0, 0.0);
  p.started(1, 0.0);
  EXPECT_FALSE(p.eta(5.0).has_value());
  p.finished(0, 10.0);
  p.started(2, 10.0);
  // At t = 12: triangle_s1 (expected 10 s, the only finished case) has run 12 s, so 0 s
  // left; triangle_s2 has 8 s left; square_s1 takes 10 s on the slot free now: the last
  // ends in 10 s.
  EXPECT_DOUBLE_EQ(*p.eta(12.0), 10.0);
  p.finished(1, 30.0);
  // Triangles now take 30 s, so triangle_s2 has 10 s left; the square takes the cases'
  // mean (20 s) on the free slot: the last ends in 20 s.
  EXPECT_DOUBLE_EQ(*p.eta(30.0), 20.0);
}

TEST(StudyProgress, StatusNamesElapsedRunningAndEta) {
  StudyProgress p = four_cases(1);
  p.started(0, 100.0);
  EXPECT_EQ(p.status(105.0), "5s elapsed, 1 running (circle_s1 5s), ETA after the first case finishes");
  p.finished(0, 160.0);
  p.started(1, 160.0);
  EXPECT_EQ(p.status(170.0), "1m10s elapsed, 1 running (triangle_s1 10s), ETA 2m50s");
}

TEST(StudyProgress, NamesAtMostThreeRunningJobs) {
  StudyProgress p = four_cases_and_a_probe(5);
  for (size_t k = 0; k < 5; ++k) p.started(k, 0.0);
  EXPECT_EQ(p.status(1.0), "1s elapsed, 5 running (circle_s1 1s, triangle_s1 1s, triangle_s2 1s, +2 more), "
                           "ETA after the first case finishes");
}

TEST(StudyProgress, FormatsDurations) {
  EXPECT_EQ(format_duration(0.4), "0s");
  EXPECT_EQ(format_duration(59.4), "59s");
  EXPECT_EQ(format_duration(192.0), "3m12s");
  EXPECT_EQ(format_duration(3900.0), "1h05m");
}

}  // namespace
