// Pat standing in the lockstep simulation (placeholder stand controller), the pure joint-PD stand toppling,
// determinism of whole runs (same seed, parallel threads), and the output writers.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "sim_host/scenarios/pat_stand_scenario.hpp"
#include "sim_host/plot/svg_plot.hpp"

namespace rmpwbc::sim {
namespace {

bool sameTable(const RunRecorder& a, const RunRecorder& b) {
  if (a.rowCount() != b.rowCount() || a.columnCount() != b.columnCount()) return false;
  for (std::size_t r = 0; r < a.rowCount(); ++r)
    for (std::size_t c = 0; c < a.columnCount(); ++c) {
      const double x = a.at(r, c), y = b.at(r, c);
      if (std::memcmp(&x, &y, sizeof x) != 0) return false;
    }
  return true;
}

TEST(PatStand, Stands10sWithin1cmAndSurvivesA20NLateralPush) {
  StandScenarioOptions o;
  o.duration = 10.0;
  o.push_force = 20.0;
  o.push_direction_deg = 90.0;
  o.push_start = 3.0;
  o.push_duration = 0.02;
  o.record = false;
  const StandScenarioResult r = runStandScenario(o);
  EXPECT_FALSE(r.fallen) << "fell at " << r.fall_time;
  EXPECT_NEAR(r.simulated_time, 10.0, 1e-9);
  EXPECT_LT(r.max_height_error, 0.01);
  EXPECT_EQ(r.self_collisions, 0u);
  std::printf("max height error %.4f m, lateral excursion %.4f m, RTF %.1f\n", r.max_height_error,
              r.max_lateral_excursion, r.real_time_factor);
}

TEST(PatStand, SurvivesThe20NPushFromTheOtherSideAndOtherSeeds) {
  // Seeds 3 and 10 toppled with a 3 N m torque weight in the LQR; all of 1-10 stand with 1 N m.
  for (std::uint64_t seed : {2u, 3u, 4u, 10u}) {
    SCOPED_TRACE(seed);
    StandScenarioOptions o;
    o.duration = 5.0;
    o.seed = seed;
    o.push_force = 20.0;
    o.push_direction_deg = -90.0;
    o.record = false;
    const StandScenarioResult r = runStandScenario(o);
    EXPECT_FALSE(r.fallen) << "seed " << seed;
    EXPECT_LT(r.max_height_error, 0.01) << "seed " << seed;
  }
}

TEST(PatStand, TheDirectTorquePathStandsToo) {
  StandScenarioOptions o;
  o.duration = 5.0;
  o.push_force = 20.0;
  o.actuation = PatActuation::kDirect;
  o.record = false;
  const StandScenarioResult r = runStandScenario(o);
  EXPECT_FALSE(r.fallen) << "fell at " << r.fall_time;
  EXPECT_LT(r.max_height_error, 0.01);
}

TEST(PatStand, PureJointPdStandTopples) {
  StandScenarioOptions o;
  o.duration = 5.0;
  o.balance = false;
  o.record = false;
  const StandScenarioResult r = runStandScenario(o);
  EXPECT_TRUE(r.fallen);
}

TEST(PatStand, SameSeedGivesBitIdenticalRunsAlsoInParallelThreads) {
  StandScenarioOptions o;
  o.duration = 1.5;
  o.push_force = 20.0;
  o.push_start = 0.5;
  const StandScenarioResult a = runStandScenario(o);
  StandScenarioResult b, c;
  std::thread t1([&] { b = runStandScenario(o); });
  std::thread t2([&] { c = runStandScenario(o); });
  t1.join();
  t2.join();
  ASSERT_GT(a.table.rowCount(), 0u);
  EXPECT_TRUE(sameTable(a.table, b.table));
  EXPECT_TRUE(sameTable(a.table, c.table));
  StandScenarioOptions other = o;
  other.seed = 99;
  EXPECT_FALSE(sameTable(a.table, runStandScenario(other).table));
}

TEST(PatStand, WritesCsvJsonAndSvg) {
  StandScenarioOptions o;
  o.duration = 0.2;
  const StandScenarioResult r = runStandScenario(o);
  const auto dir = std::filesystem::path(RMPWBC_BINARY_DIR) / "test_outputs" / "sim_stand";
  writeStandOutputs(o, r, dir.string());
  for (const char* f : {"stand.csv", "stand.json", "stand.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    EXPECT_GT(std::filesystem::file_size(dir / f), 100u) << f;
  }
  std::ifstream csv(dir / "stand.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t,q_px,q_py,q_pz", 0), 0u) << header;
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 100u);
}

TEST(SvgPlot, RendersPanelsAndSurvivesEmptyOrConstantData) {
  PlotFigure f;
  f.title = "t<e>st";
  f.panels.push_back(PlotPanel{"a", {PlotSeries{"line", {0, 1, 2}, {1, 1, 1}}}, {1.0}});
  f.panels.push_back(PlotPanel{"empty", {}, {}});
  const std::string svg = renderSvg(f);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("t&lt;e&gt;st"), std::string::npos);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

}  // namespace
}  // namespace rmpwbc::sim
