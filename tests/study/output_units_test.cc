// Tables carry the study-file units beside SI (WithUserUnits): checked against the unit
// definitions (1 rpm = 2π/60 rad/s, 1° = π/180 rad, 1 °F of deviation = 5/9 K).

#include <gtest/gtest.h>

#include <cmath>

#include "design/study/output.h"

namespace design::study {
namespace {

TEST(OutputUnits, SpeedsAnglesAndTemperaturesGetTheirStudyUnitsBeside) {
  CsvTable t;
  t.comment = "a box";
  t.columns = {"speed_rad_s",    "misalignment_rad",     "temperature_deviation_K",
               "exponent_per_s", "critical_speed_rad_s", "torsional_stiffness_Nm_rad",
               "frequency_rad_s"};
  t.rows = {{2 * M_PI * 4815 / 60, 8 * M_PI / 180, 100.0 * 5 / 9, -0.05, 10.0, 3.0, 7.0}};
  const CsvTable u = WithUserUnits(t);
  EXPECT_EQ(u.comment, t.comment);
  // The SI columns as they were, then the second set in study units.
  std::vector<std::string> expected = t.columns;
  for (const char* c :
       {"speed_rpm", "misalignment_deg", "temperature_deviation_degF", "critical_speed_rpm"}) {
    expected.push_back(c);
  }
  EXPECT_EQ(u.columns, expected);
  ASSERT_EQ(u.rows.size(), 1u);
  const std::vector<double>& r = u.rows[0];
  ASSERT_EQ(r.size(), expected.size());
  EXPECT_NEAR(r[u.Column("speed_rpm")], 4815, 1e-9);
  EXPECT_NEAR(r[u.Column("misalignment_deg")], 8, 1e-12);
  EXPECT_NEAR(r[u.Column("temperature_deviation_degF")], 100, 1e-12);
  EXPECT_NEAR(r[u.Column("critical_speed_rpm")], 10 * 60 / (2 * M_PI), 1e-12);
  // SI columns unchanged, bit for bit, at their positions.
  for (std::size_t c = 0; c < t.columns.size(); ++c) EXPECT_EQ(r[c], t.rows[0][c]) << c;
}

TEST(OutputUnits, ATableWithoutSuchColumnsOrWithTheCompanionAlreadyIsUnchanged) {
  CsvTable t;
  t.columns = {"speed_rad_s", "speed_rpm", "kp_A_m"};
  t.rows = {{1.0, 2.0, 3.0}};
  const CsvTable u = WithUserUnits(t);
  EXPECT_EQ(u.columns, t.columns);
  EXPECT_EQ(u.rows, t.rows);
}

}  // namespace
}  // namespace design::study
