// analyze conservation on a hand-written diagnostics.tsv whose drifts are known exactly
// (values chosen so that the expected numbers are simple; tolerance 1e-12 relative, rounding).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "sph/analysis/conservation.hpp"
#include "sph/core/error.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace sph;

const char* header =
    "step\ttime\tdt\tE_kin\tE_int\tE_pot\tE_tot\tp_x\tp_y\tp_z\tL_x\tL_y\tL_z\twall_s\t"
    "updates_per_s\tt_density\tt_forces\n";

void write_hand_table(const std::string& path) {
  std::ofstream(path)
      << header << "0\t0\t0\t10\t50\t-100\t-40\t0\t0\t0\t0\t0\t100\t0\t0\t0\t0\n"
      << "1\t0.1\t0.1\t20\t45\t-104\t-39\t3\t4\t0\t0\t0\t101\t2\t1000\t0.5\t1\n"
      << "2\t0.2\t0.1\t30\t40\t-110.5\t-40.5\t0\t0\t1e-3\t0\t0\t99\t6\t4000\t0.5\t2\n";
}

TEST(AnalysisConservation, DriftsAndCostFromAHandWrittenTable) {
  test::TempDir dir;
  write_hand_table(dir.file("diagnostics.tsv"));
  const auto r = analysis::conservation_report(dir.path().string());
  EXPECT_EQ(r.get("rows"), 3);
  EXPECT_EQ(r.get("steps"), 2);
  EXPECT_EQ(r.get("E_scale"), 110.5);
  EXPECT_NEAR(r.get("dE_rel_max"), 1.0 / 110.5, 1e-12);  // max |dE| = 1 (row 1)
  EXPECT_NEAR(r.get("dE_rel_end"), 0.5 / 110.5, 1e-12);
  EXPECT_NEAR(r.get("dp_abs_max"), 5.0, 1e-12);  // |(3, 4, 0)|
  EXPECT_NEAR(r.get("dp_abs_end"), 1e-3, 1e-15);
  EXPECT_TRUE(std::isnan(r.get("dp_rel_max")));  // no p_scale column
  EXPECT_NEAR(r.get("dL_rel_max"), 1.0 / 101, 1e-12);
  EXPECT_EQ(r.get("wall_s"), 6);
  EXPECT_NEAR(r.get("mean_updates_per_s"), (1000 * 2 + 4000 * 4) / 6.0, 1e-9);
  EXPECT_EQ(r.get("t_density_total_s"), 1.0);
  EXPECT_EQ(r.get("t_forces_total_s"), 3.0);
  // The table itself may be given instead of the folder.
  EXPECT_EQ(analysis::conservation_report(dir.file("diagnostics.tsv")).get("wall_s"), 6);
  EXPECT_NE(analysis::format_report_json(r).find("\"dp_rel_max\": null"), std::string::npos);
}

TEST(AnalysisConservation, HistoryRowByRowAgreesWithTheReport) {
  // The plot's series: signed energy drift over E_scale, |dp| and |dL| / max|L| per row; their
  // extremes are the report's maxima (same table as above).
  test::TempDir dir;
  write_hand_table(dir.file("diagnostics.tsv"));
  const auto h = analysis::conservation_history(dir.path().string());
  ASSERT_EQ(h.time.size(), 3u);
  EXPECT_EQ(h.dt[1], 0.1);
  EXPECT_EQ(h.energy[0], 0.0);
  EXPECT_NEAR(h.energy[1], 1.0 / 110.5, 1e-12);
  EXPECT_NEAR(h.energy[2], -0.5 / 110.5, 1e-12);
  EXPECT_FALSE(h.momentum_relative);
  EXPECT_NEAR(h.momentum[1], 5.0, 1e-12);
  EXPECT_TRUE(h.angular_relative);
  EXPECT_NEAR(h.angular_momentum[2], 1.0 / 101, 1e-12);
}

TEST(AnalysisConservation, BadInputNamesTheFile) {
  test::TempDir dir;
  auto message = [](const std::string& path) {
    try {
      analysis::conservation_report(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir.path().string()).find("no diagnostics.tsv"), std::string::npos);
  std::ofstream(dir.file("diagnostics.tsv")).close();
  EXPECT_NE(message(dir.path().string()).find("is empty"), std::string::npos);
  std::ofstream(dir.file("diagnostics.tsv")) << "step\ttime\n0\t0\n";
  EXPECT_NE(message(dir.path().string()).find("lacks the column 'E_kin'"), std::string::npos);
  std::ofstream(dir.file("diagnostics.tsv")) << header << "0\t0\t0\tx\n";
  EXPECT_NE(message(dir.path().string()).find("line 2"), std::string::npos);
  EXPECT_NE(message(dir.file("nope")).find("nope"), std::string::npos);
}

}  // namespace
