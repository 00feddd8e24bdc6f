// The benchmark suites' machinery (bench/): order statistics and power-law slopes, selection
// patterns and their errors, a quick QP suite measured in process (its solutions checked by
// their KKT residuals, warm starts by their iterations), results.json read back field by field,
// malformed documents named, and the comparison's verdicts on runs of known spread.
#include <gtest/gtest.h>

#include <cmath>

#include <stride/bench/compare.hpp>
#include <stride/bench/results.hpp>
#include <stride/bench/runner.hpp>
#include <stride/bench/sampler.hpp>

namespace stride::bench {
namespace {

TEST(BenchStatistics, OrderStatisticsOfKnownSamples) {
  std::vector<double> samples;
  for (int i = 100; i >= 0; --i) samples.push_back(i);  // 0..100, reversed
  const TimeSummary t = summarize(samples);
  EXPECT_EQ(t.median, 50);
  EXPECT_EQ(t.p10, 10);
  EXPECT_EQ(t.p90, 90);
  EXPECT_EQ(t.max, 100);
  EXPECT_EQ(t.p99, 99);
  EXPECT_EQ(t.p99_9, 100);
  EXPECT_EQ(t.count, 101);
  EXPECT_EQ(summarize({}).count, 0);
  EXPECT_EQ(summarize({7.0}).median, 7.0);
  EXPECT_EQ(summarize({4.0, 1.0, 3.0, 2.0}).median, 2.5);  // even count: the middle two's mean
}

TEST(BenchSampler, SamplesWithACompileAreDroppedWithTheirPhases) {
  Sampler sampler(4);
  for (int k = 0; k < 4; ++k) {
    sampler.begin();
    if (k == 1) {
      const platform::CompileScope compiling;  // as a JIT compile on first use
      volatile double x = 0;
      for (int i = 0; i < 1000; ++i) x = x + i;
    }
    const bool kept = sampler.end();
    EXPECT_EQ(kept, k != 1) << k;
    if (kept) sampler.phases(10.0 * k, 1.0);
  }
  EXPECT_EQ(sampler.samples(), 3);
  Cell cell;
  sampler.finish(cell);
  EXPECT_EQ(cell.time_us.count, 3);
  EXPECT_EQ(cell.preparation_us.count, 3);
  EXPECT_EQ(cell.preparation_us.median, 20.0);  // of samples 0, 2, 3
  EXPECT_GE(cell.compile_ms, 0.0);
  EXPECT_NE(cell.message.find("1 samples with a JIT compile left out"), std::string::npos) << cell.message;
}

TEST(BenchStatistics, SlopeOfAPowerLaw) {
  std::vector<double> x, y;
  for (const double v : {6.0, 12.0, 18.0, 48.0}) {
    x.push_back(v);
    y.push_back(3.0 * std::pow(v, 2.5));
  }
  EXPECT_NEAR(loglog_slope(x, y), 2.5, 1e-12);
  EXPECT_TRUE(std::isnan(loglog_slope({1.0}, {2.0})));
  EXPECT_TRUE(std::isnan(loglog_slope({1.0, 1.0}, {2.0, 3.0})));
  EXPECT_TRUE(std::isnan(loglog_slope({1.0, 2.0}, {0.0, 3.0})));
}

TEST(BenchSelection, Patterns) {
  EXPECT_TRUE(matches_pattern("hanging_chain_*", "hanging_chain_3"));
  EXPECT_TRUE(matches_pattern("*chain*", "hanging_chain_3"));
  EXPECT_TRUE(matches_pattern("rti", "rti"));
  EXPECT_FALSE(matches_pattern("rti", "rti2"));
  EXPECT_FALSE(matches_pattern("hanging_chain_*", "cart_pole"));
  EXPECT_TRUE(matches_pattern("*", ""));
}

TEST(BenchSelection, UnknownNamesAreUsageErrors) {
  SuiteOptions quick;
  quick.quick = true;
  try {
    plan_cells({{"qpp"}, {}, {}}, quick);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--suite 'qpp' is not one of"), std::string::npos) << e.what();
  }
  try {
    plan_cells({{"all", "qpp"}, {}, {}}, quick);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--suite 'qpp'"), std::string::npos) << e.what();
  }
  try {
    plan_cells({{"qp", "walking"}, {"herdt2010"}, {"soft_qp"}}, quick);  // each matches, no cell both
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no cell has one of the --problems and one of the --solvers"), std::string::npos)
        << e.what();
  }
  try {
    plan_cells({{"qp"}, {}, {"ipopt"}}, quick);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--solvers 'ipopt' matches none"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("dense_qp"), std::string::npos) << e.what();
  }
}

TEST(BenchSelection, BaselinesRunWhateverTheFilters) {
  SuiteOptions quick;
  quick.quick = true;
  const std::vector<CellPlan> plans = plan_cells({{"qp"}, {"walking_qp_64x136"}, {"soft_qp"}}, quick);
  std::vector<std::string> ids;
  for (const CellPlan& p : plans) ids.push_back(p.cell.id());
  EXPECT_EQ(ids, (std::vector<std::string>{"qp/walking_qp_36x80/dense_qp/-/warm", "qp/walking_qp_64x136/soft_qp/-/cold",
                                           "qp/walking_qp_64x136/soft_qp/-/warm"}));
}

TEST(BenchQpSuite, SolvesToTheKktConditionsAndWarmStartsSaveIterations) {
  SuiteOptions quick;
  quick.quick = true;
  std::vector<CellPlan> plans = plan_cells({{"qp"}, {"walking_qp_36x80"}, {}}, quick);
  int progress_calls = 0;
  const std::vector<Cell> cells = run_cells(plans, [&](int done, int total, const Cell&) {
    EXPECT_LE(done, total);
    ++progress_calls;
  });
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(progress_calls, 5);  // before each cell, and at the end
  std::map<std::string, const Cell*> by_id;
  for (const Cell& c : cells) {
    by_id[c.id()] = &c;
    EXPECT_EQ(c.status, "solved") << c.id() << ": " << c.message;
    EXPECT_EQ(c.time_us.count, 39) << c.id();  // 40 QPs, the first untimed
    EXPECT_LE(c.stationarity, 1e-9) << c.id();
    EXPECT_LE(c.primal_infeasibility, 1e-9) << c.id();
    EXPECT_LE(c.complementarity, 1e-9) << c.id();
    EXPECT_TRUE(std::isfinite(c.ratio)) << c.id();
  }
  EXPECT_EQ(by_id.at("qp/walking_qp_36x80/dense_qp/-/warm")->ratio, 1.0);
  for (const char* solver : {"dense_qp", "soft_qp"}) {
    const std::string prefix = std::string("qp/walking_qp_36x80/") + solver + "/-/";
    EXPECT_LT(by_id.at(prefix + "warm")->iterations, by_id.at(prefix + "cold")->iterations) << solver;
  }
}

Results two_cell_results() {
  Results r;
  r.environment = {{"stride", {{"commit", "abc1234"}}}, {"date", "2026-12-22T08:00:00Z"}, {"machine", {{"cpu", "test CPU"}}}};
  Cell a;
  a.suite = "qp";
  a.problem = "p";
  a.solver = "s";
  a.baseline = a.id();
  a.status = "solved";
  a.repeats = 3;
  a.iterations = 4.5;
  a.stationarity = 1e-12;
  a.time_us = {10.0, 9.0, 11.0, 12.0, 30, 11.5, 12.0};
  a.allocations = 0.0;
  a.ratio = 1.0;
  a.size = {{"n", 36}};
  Cell b = a;
  b.variant = "warm";
  b.time_us = {5.0, 4.0, 6.0, 7.0, 30, 6.5, 7.0};
  b.ratio = 0.5;
  b.allocations.reset();
  r.cells = {a, b};
  r.scaling = {{"qp", "s", "-", "-", "n", {a.id()}, {36}, {10.0}, 2.0}};
  return r;
}

TEST(BenchResults, JsonRoundTrip) {
  const Results r = two_cell_results();
  const Results back = results_from_json(to_json(r), "test");
  ASSERT_EQ(back.cells.size(), 2u);
  EXPECT_EQ(back.cells[1].id(), "qp/p/s/-/warm");
  EXPECT_EQ(back.cells[0].time_us.p90, 11.0);
  EXPECT_EQ(back.cells[0].time_us.p99, 11.5);
  EXPECT_EQ(back.cells[0].iterations, 4.5);
  EXPECT_EQ(back.cells[0].allocations, 0.0);
  EXPECT_FALSE(back.cells[1].allocations.has_value());
  EXPECT_TRUE(std::isnan(back.cells[0].objective));  // NaN travels as null
  EXPECT_EQ(back.cells[0].size.at("n"), 36);
  ASSERT_EQ(back.scaling.size(), 1u);
  EXPECT_EQ(back.scaling[0].slope, 2.0);
  EXPECT_EQ(to_json(back), to_json(r));
}

TEST(BenchResults, MalformedDocumentsAreNamed) {
  const auto error_of = [](const nlohmann::json& d) {
    try {
      results_from_json(d, "A.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  nlohmann::json d = to_json(two_cell_results());
  EXPECT_EQ(error_of(nlohmann::json::array()), "A.json: not a JSON object");
  nlohmann::json bad = d;
  bad["format"] = "other";
  EXPECT_NE(error_of(bad).find("A.json: format is not"), std::string::npos);
  bad = d;
  bad["cells"][1].erase("time_us");
  EXPECT_EQ(error_of(bad), "A.json: cells[1].time_us is missing");
  bad = d;
  bad["cells"][0]["time_us"]["p10"] = 50.0;
  EXPECT_EQ(error_of(bad), "A.json: cells[0].time_us is not ordered p10 <= median <= p90 <= p99 <= p99_9 <= max");
  bad = d;
  bad["cells"][0]["repeats"] = 2.5;
  EXPECT_EQ(error_of(bad), "A.json: cells[0].repeats is not a count (an integer from 0 to 1e9)");
  bad = d;
  bad["cells"][0]["time_us"]["count"] = nullptr;
  EXPECT_EQ(error_of(bad), "A.json: cells[0].time_us.count is not a count (an integer from 0 to 1e9)");
  bad = d;
  bad["cells"][0]["iterations"] = "many";
  EXPECT_EQ(error_of(bad), "A.json: cells[0].iterations is not a number or null");
  bad = d;
  bad["cells"][0]["id"] = "qp/x";
  EXPECT_EQ(error_of(bad), "A.json: cells[0].id is not suite/problem/solver/integrator/variant");
}

TEST(BenchResults, MarkdownHasOneRowPerCellAndTheFits) {
  const std::string md = results_markdown(two_cell_results());
  EXPECT_NE(md.find("## qp"), std::string::npos);
  EXPECT_NE(md.find("| p | s | - | warm | solved | 4.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("1 ★"), std::string::npos) << md;
  EXPECT_NE(md.find("## Scaling"), std::string::npos);
}

TEST(BenchCompare, VerdictsBeyondTheSpreadOnly) {
  const Results a = two_cell_results();
  Results b = a;
  b.cells[0].time_us = {10.5, 9.5, 11.5, 12.0, 30};  // overlaps A's 9–11: within spread
  b.cells[1].time_us = {8.0, 7.5, 8.5, 9.0, 30};     // clear of A's 4–6: slower
  Cell extra = b.cells[0];
  extra.variant = "new";
  b.cells.push_back(extra);
  std::vector<CellChange> changes = compare_results(a, b);
  ASSERT_EQ(changes.size(), 3u);
  EXPECT_EQ(changes[0].verdict, "within spread");
  EXPECT_NEAR(changes[0].ratio, 1.05, 1e-12);
  EXPECT_EQ(changes[1].verdict, "slower");
  EXPECT_EQ(changes[2].verdict, "only in B");
  b.cells[1].time_us = {2.0, 1.5, 2.5, 3.0, 30};
  EXPECT_EQ(compare_results(a, b)[1].verdict, "faster");
  b.cells[1].status = "failed";
  EXPECT_EQ(compare_results(a, b)[1].verdict, "status changed");
  const std::string md = comparison_markdown(a, b, compare_results(a, b));
  EXPECT_NE(md.find("**status changed** (solved → failed)"), std::string::npos) << md;
  EXPECT_EQ(compare_results(a, a)[1].verdict, "within spread");
}

TEST(BenchCompare, FewSamplesGiveNoVerdict) {
  const Results a = two_cell_results();
  Results b = a;
  b.cells[1].time_us = {8.0, 8.0, 8.0, 8.0, 1};  // one sample: no spread
  EXPECT_EQ(compare_results(a, b)[1].verdict, "too few samples");
  EXPECT_NEAR(compare_results(a, b)[1].ratio, 1.6, 1e-12);
}

TEST(BenchCompare, OtherMachinesCompareTheRatiosToTheBaseline) {
  Results a = two_cell_results();
  a.environment["machine"] = {{"cpu", "slow CPU"}};
  Results b = a;
  b.environment["machine"] = {{"cpu", "fast CPU"}};
  // B's machine is twice as fast throughout: both cells' times halve, their ratios stay.
  for (Cell& c : b.cells) c.time_us = {c.time_us.median / 2, c.time_us.p10 / 2, c.time_us.p90 / 2, c.time_us.max / 2, 30};
  const std::vector<CellChange> changes = compare_results(a, b);
  EXPECT_EQ(changes[0].verdict, "within spread");
  EXPECT_NEAR(changes[1].ratio, 1.0, 1e-12);
  EXPECT_EQ(changes[1].verdict, "within spread");
  b.cells[1].time_us = {4.0, 3.5, 4.5, 5.0, 30};  // 0.8 of its baseline against A's 0.5: slower
  EXPECT_EQ(compare_results(a, b)[1].verdict, "slower");
  EXPECT_NE(comparison_markdown(a, b, compare_results(a, b)).find("other (or unknown) CPU models"), std::string::npos);
  b.cells[1].baseline = "qp/elsewhere/s/-/-";  // a ratio to another cell compares nothing
  EXPECT_EQ(compare_results(a, b)[1].verdict, "baseline changed");
}

TEST(BenchCompare, UnknownCpusAreNotTheSameMachine) {
  Results a = two_cell_results();
  a.environment["machine"] = {{"cpu", "unknown"}};
  Results b = a;
  for (Cell& c : b.cells) c.time_us = {c.time_us.median / 2, c.time_us.p10 / 2, c.time_us.p90 / 2, c.time_us.max / 2, 30};
  EXPECT_EQ(compare_results(a, b)[1].verdict, "within spread");  // by the ratios, which stayed
}

}  // namespace
}  // namespace stride::bench
