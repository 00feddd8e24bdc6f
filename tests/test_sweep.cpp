// The §3.4 sweep (issue 16): sweep files, scenario overrides, result rows; and the thesis' claims
// 8 and 9 measured on the grid of sweeps/section_3_4.yaml (432 walks of 10 s; the numbers are
// printed for the note).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <stride/walking/sweep.hpp>

namespace stride::walking {
namespace {

const std::filesystem::path kSource = STRIDE_SOURCE_DIR;

TEST(Sweep, RunsEnumerateTheGridWithTheLastAxisFastest) {
  const SweepSpec spec = load_sweep(kSource / "sweeps/quick.yaml");
  EXPECT_EQ(spec.name, "quick");
  ASSERT_EQ(spec.grid.size(), 3u);
  EXPECT_EQ(spec.run_count(), 4);
  const std::vector<ScenarioOverride> first = spec.run(0), second = spec.run(1), last = spec.run(3);
  EXPECT_EQ(first[1].key, "references[1].vx");
  EXPECT_EQ(first[1].value, "0.3");
  EXPECT_EQ(first[2].value, "foot_polygon");
  EXPECT_EQ(second[1].value, "0.3");
  EXPECT_EQ(second[2].value, "com_polyhedron_toes");
  EXPECT_EQ(last[1].value, "0.6");
  EXPECT_EQ(spec.velocity_x, "references[1].vx");
  ASSERT_EQ(spec.trajectories_at.size(), 1u);
}

TEST(Sweep, OverridesReachListItemsAndCreateMissingSections) {
  const std::filesystem::path base = kSource / "scenarios/walk_com_polyhedron.yaml";
  const Scenario s = load_scenario(base, {{"references[1].vx", "0.45"},
                                          {"controller.capture_margin", "0.02"},
                                          {"pushes", "[{time: 2.0, dvy: 0.1}]"},
                                          {"reachability.constraints", "com_polyhedron_toes"}});
  ASSERT_EQ(s.references.size(), 2u);
  EXPECT_EQ(s.references[1].vx, 0.45);
  EXPECT_EQ(s.references[1].start, 0.8) << "the rest of the item is kept";
  EXPECT_EQ(s.controller.capture_margin, 0.02);
  ASSERT_EQ(s.pushes.size(), 1u);
  EXPECT_EQ(s.pushes[0].dvy, 0.1);
  EXPECT_TRUE(s.reachability.uses_toes());
  const auto error = [&](const ScenarioOverride& o) -> std::string {
    try {
      (void)load_scenario(base, {o});
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error({"references[7].vx", "1"}).find("no item [7] there (2 items)"), std::string::npos);
  EXPECT_NE(error({"robot.com_height.x", "1"}).find("'x' lies inside a value that is not a map"), std::string::npos);
  EXPECT_NE(error({"references[a].vx", "1"}).find("'[a]' is not a list index"), std::string::npos);
  EXPECT_NE(error({"robot.com_height", "[1, "}).find("the value is not YAML"), std::string::npos);
  EXPECT_NE(error({"robot.com_height", "-1"}).find("robot.com_height"), std::string::npos) << "the loader's checks";
}

TEST(Sweep, RowsSurviveTheirCsvLineAndFailedRunsAreRows) {
  const SweepSpec spec = load_sweep(kSource / "sweeps/quick.yaml");
  const SweepRow chapter2 = run_sweep_point(spec, 2);  // chapter 2's scheme at 0.6 m/s
  EXPECT_EQ(chapter2.status, "ok") << chapter2.message;
  EXPECT_EQ(chapter2.max_toe_angle, 0.0) << "no toes";
  const SweepRow row = run_sweep_point(spec, 3);
  EXPECT_EQ(row.status, "ok") << row.message;
  EXPECT_GT(row.max_toe_angle, 0.0);
  const SweepRow back = parse_sweep_csv_line(sweep_csv_line(row), 3);
  EXPECT_EQ(sweep_csv_line(back), sweep_csv_line(row));
  EXPECT_EQ(back.mean_vx, row.mean_vx) << "17 digits: exact";

  SweepSpec too_high = spec;
  too_high.grid.push_back({"robot.com_height", {"0.90"}});
  const SweepRow error = run_sweep_point(too_high, 3);
  EXPECT_EQ(error.status, "error");
  EXPECT_NE(error.message.find("outside the heights the biped's legs reach"), std::string::npos) << error.message;
  EXPECT_THROW((void)parse_sweep_csv_line("1,2,3", 3), std::runtime_error);
}

// Claims 8 and 9 of §3.4 on the whole grid: 6 CoM heights x 3 redirection speeds x 8 references x
// 3 schemes, each a 10 s walk judged on the biped.
TEST(Section34, PolyhedraMakeEveryWalkRealisableAndToesWalkFaster) {
  SweepSpec spec = load_sweep(kSource / "sweeps/section_3_4.yaml");
  ASSERT_EQ(spec.run_count(), 432);
  ASSERT_TRUE(spec.multibody);
  spec.multibody = false;  // the claims here are the walks'; Section34.Energy has the truth's
  std::vector<SweepRow> rows;
  for (int i = 0; i < spec.run_count(); ++i) rows.push_back(run_sweep_point(spec, i));
  const auto value = [](const SweepRow& r, std::size_t axis) { return std::stod(r.values[axis]); };
  enum { Height, Speed, Reference, Scheme };
  std::map<std::string, int> unrealisable, errors, runs;
  std::map<std::string, double> fastest;  // over walks that neither fell nor had an unrealisable sample
  for (const SweepRow& r : rows) {
    const std::string& scheme = r.values[Scheme];
    ++runs[scheme];
    if (r.status == "error") {
      ++errors[scheme];
      EXPECT_NE(r.message.find("outside the heights the biped's legs reach"), std::string::npos) << r.message;
      EXPECT_NE(scheme, "foot_polygon") << "chapter 2's scheme does not look at the legs";
      continue;
    }
    unrealisable[scheme] += r.unrealisable_samples;
    if (r.status == "ok" && r.unrealisable_samples == 0) fastest[scheme] = std::max(fastest[scheme], r.mean_vx);
  }
  // Claim 9: the polyhedral schemes generate only realisable walks; chapter 2's does not, at high
  // references or high CoM.
  EXPECT_EQ(unrealisable["com_polyhedron"], 0);
  EXPECT_EQ(unrealisable["com_polyhedron_toes"], 0);
  EXPECT_GT(unrealisable["foot_polygon"], 1000);
  for (const SweepRow& r : rows)
    if (r.values[Scheme] == "foot_polygon" && value(r, Reference) >= 0.6) {
      EXPECT_GT(r.unrealisable_samples, 0) << "run " << r.index;
    }
  // Claim 8: toes raise the largest attained forward speed, most where the CoM is high.
  EXPECT_GT(fastest["com_polyhedron_toes"], fastest["com_polyhedron"] + 0.005);
  double at_084[2] = {0.0, 0.0};
  for (const SweepRow& r : rows)
    if (r.status == "ok" && std::abs(value(r, Height) - 0.84) < 1e-9 && r.values[Scheme] != "foot_polygon")
      at_084[r.values[Scheme] == "com_polyhedron_toes"] = std::max(at_084[r.values[Scheme] == "com_polyhedron_toes"], r.mean_vx);
  EXPECT_GT(at_084[1], at_084[0] + 0.03);
  // Figure 3.5's plateau: where the reference is out of reach the polyhedral schemes slow down and
  // keep walking (no fall, no infeasible sample); chapter 2's falls.
  int falls[2] = {0, 0};
  for (const SweepRow& r : rows) {
    if (r.status == "error" || value(r, Height) != 0.80 || value(r, Reference) != 0.8) continue;
    if (r.values[Scheme] == "foot_polygon") {
      falls[0] += r.status == "fell";
      continue;
    }
    EXPECT_EQ(r.status, "ok") << "run " << r.index;
    EXPECT_EQ(r.infeasible_samples, 0) << "run " << r.index;
    EXPECT_LT(r.mean_vx, 0.5) << "run " << r.index;
    falls[1] += r.status == "fell";
  }
  EXPECT_EQ(falls[0], 3);
  EXPECT_EQ(falls[1], 0);
  // Figure 3.6: the polyhedral scheme places the feet farther ahead of the CoM.
  double lead[3] = {0.0, 0.0, 0.0};
  for (const SweepRow& r : rows)
    if (value(r, Height) == 0.80 && value(r, Speed) == 0.05 && value(r, Reference) == 0.6)
      lead[r.values[Scheme] == "foot_polygon" ? 0 : r.values[Scheme] == "com_polyhedron" ? 1 : 2] = r.mean_foot_lead;
  EXPECT_GT(lead[1], lead[0] + 0.05);
  std::cout << "[ info     ] unrealisable samples: foot polygon " << unrealisable["foot_polygon"] << " (of "
            << runs["foot_polygon"] << " walks), polyhedron " << unrealisable["com_polyhedron"] << ", with toes "
            << unrealisable["com_polyhedron_toes"] << "; walks stopped at unreachable heights: "
            << errors["com_polyhedron"] << ", " << errors["com_polyhedron_toes"] << "\n"
            << "[ info     ] fastest realisable walk: foot polygon " << fastest["foot_polygon"] << " m/s, polyhedron "
            << fastest["com_polyhedron"] << ", with toes " << fastest["com_polyhedron_toes"] << "; at 0.84 m "
            << at_084[0] << " and " << at_084[1] << "\n"
            << "[ info     ] foot lead at 0.6 m/s, 0.80 m: " << lead[0] << ", " << lead[1] << ", " << lead[2] << " m\n";
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Figure 3.4 and appendix C on the grid's row at 0.84 m (the height where toes matter most for
// speed), redirection speeds 0 and 0.05 m/s: the polyhedral schemes with and without toes, every
// walk judged by the multibody truth.
TEST(Section34, EnergyAndTheTrueCoPOnTheBiped) {
  SweepSpec spec = load_sweep(kSource / "sweeps/section_3_4.yaml");
  enum { Height, Speed, Reference, Scheme };
  ASSERT_EQ(spec.grid[Scheme].key, "reachability.constraints");
  spec.grid[Height].values = {"0.84"};
  spec.grid[Speed].values = {"0.0", "0.05"};  // 32 walks (the sanitizer build runs them too)
  spec.grid[Scheme].values = {"com_polyhedron", "com_polyhedron_toes"};
  std::vector<SweepRow> rows;
  for (int i = 0; i < spec.run_count(); ++i) rows.push_back(run_sweep_point(spec, i));
  const auto realisable = [](const SweepRow& r) { return r.status == "ok" && r.unrealisable_samples == 0; };
  std::map<std::string, std::vector<double>> ratio_slow, ratio_fast;  // toes / flat, (3.24) and (3.25)
  double worst_margin[2] = {1.0, 1.0};
  int compared = 0;
  for (std::size_t i = 0; i + 1 < rows.size(); i += 2) {  // the scheme varies fastest: pairs
    const SweepRow& flat = rows[i];
    const SweepRow& toes = rows[i + 1];
    ASSERT_EQ(flat.values[Scheme], "com_polyhedron");
    ASSERT_EQ(toes.values[Scheme], "com_polyhedron_toes");
    ASSERT_EQ(std::vector<std::string>(flat.values.begin(), flat.values.end() - 1),
              std::vector<std::string>(toes.values.begin(), toes.values.end() - 1));
    for (const SweepRow* r : {&flat, &toes}) {
      if (!realisable(*r)) continue;
      EXPECT_TRUE(std::isfinite(r->torque_squared) && r->torque_squared > 0.0) << "run " << r->index;
      EXPECT_TRUE(std::isfinite(r->joint_work) && r->joint_work > 0.0) << "run " << r->index;
      EXPECT_GT(r->cop_error_max, 0.0);
      worst_margin[r == &toes] = std::min(worst_margin[r == &toes], r->true_cop_margin);
    }
    if (!realisable(flat) || !realisable(toes)) continue;
    ++compared;
    auto& ratios = std::stod(flat.values[Reference]) > 0.3 ? ratio_fast : ratio_slow;
    ratios["3.24"].push_back(toes.torque_squared / flat.torque_squared);
    ratios["3.25"].push_back(toes.joint_work / flat.joint_work);
  }
  ASSERT_GT(compared, 10);
  // §3.4: toes lower the torque criterion (3.24) above 0.3 m/s, and not below it; here by about
  // 10 %. The work criterion (3.25) rises instead: (3.12) turns the heel up by 45° within a
  // sample or so, and the legs work to follow.
  EXPECT_LT(median(ratio_fast["3.24"]), 0.97);
  EXPECT_GT(median(ratio_slow["3.24"]), 0.99);
  EXPECT_GT(median(ratio_fast["3.25"]), 1.5);
  // Appendix C: on the stance toe the point mass's CoP deviates most from the true one — the
  // heel's turn about the toe (3.12) swings the legs — so the true CoP leaves the toe segment
  // farther than it ever leaves the flat sole.
  EXPECT_LT(worst_margin[1], worst_margin[0] - 0.02);
  // The point mass errs more the faster the walk: per redirection speed and scheme, the fastest
  // realisable walk's largest CoP error exceeds the slowest's.
  for (std::size_t speed = 0; speed < spec.grid[Speed].values.size(); ++speed)
    for (int scheme = 0; scheme < 2; ++scheme) {
      const SweepRow* slowest = nullptr;
      const SweepRow* fastest = nullptr;
      for (const SweepRow& r : rows)
        if (r.values[Speed] == spec.grid[Speed].values[speed] && r.values[Scheme] == spec.grid[Scheme].values[scheme] &&
            realisable(r)) {
          if (!slowest || r.mean_vx < slowest->mean_vx) slowest = &r;
          if (!fastest || r.mean_vx > fastest->mean_vx) fastest = &r;
        }
      ASSERT_TRUE(slowest && fastest);
      EXPECT_GT(fastest->cop_error_max, slowest->cop_error_max) << "runs " << slowest->index << ", " << fastest->index;
    }
  std::cout << "[ info     ] at 0.84 m, toes / no toes (median over " << compared << " matched realisable walks): (3.24) "
            << median(ratio_slow["3.24"]) << " up to 0.3 m/s, " << median(ratio_fast["3.24"]) << " above; (3.25) "
            << median(ratio_slow["3.25"]) << ", " << median(ratio_fast["3.25"]) << "; worst true CoP margin "
            << worst_margin[0] << " m flat, " << worst_margin[1] << " m with toes\n";
}

}  // namespace
}  // namespace stride::walking
