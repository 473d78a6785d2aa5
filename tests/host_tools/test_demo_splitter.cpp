// The demonstration splitter of `roam record` (roam_demonstrations/demo_splitter.hpp) on
// synthetic recordings: minimum-jerk moves between rests, sampled at 100 Hz, with and without
// sensor noise; and the CSV it becomes (write_demonstration_csv), read back as `roam learn`
// reads it.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "host_checks.hpp"
#include "roam_demonstrations/demo_player.hpp"
#include "roam_demonstrations/demo_splitter.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_schema/errors.hpp"

using roam_host::DemoSplitter;
using roam_host::SplitEvent;
using roam_host::SplitterConfig;

namespace {

constexpr double kDt = 0.01;  // 100 Hz

SplitterConfig config_2d(double start_speed = 1.0) {
  SplitterConfig c;
  c.dimension = 2;
  c.start_speed = start_speed;
  c.rest_s = 0.5;
  c.window_s = 0.1;
  c.min_duration_s = 0.5;
  return c;
}

// A piece of a recording: rest at `from` for rest_s, or a minimum-jerk move from `from` to `to`
// taking move_s.
struct Piece {
  double from[2];
  double to[2];
  double move_s;  // 0: a rest
  double rest_s;
};

double min_jerk(double tau) { return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau)); }

// The samples of the pieces, in order, with their times; noise (σ) added when > 0.
struct Recording {
  std::vector<double> t;
  std::vector<double> x;  // [n][2]
};

Recording record(const std::vector<Piece>& pieces, double sigma = 0.0, unsigned seed = 1) {
  Recording r;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  double t = 0.0;
  for (const Piece& p : pieces) {
    const double span = p.move_s > 0 ? p.move_s : p.rest_s;
    const int n = int(std::lround(span / kDt));
    for (int i = 0; i < n; ++i) {
      const double s = p.move_s > 0 ? min_jerk(double(i) / n) : 0.0;
      r.t.push_back(t);
      for (int d = 0; d < 2; ++d) {
        r.x.push_back(p.from[d] + s * (p.to[d] - p.from[d]) + (sigma > 0 ? noise(rng) : 0.0));
      }
      t += kDt;
    }
  }
  return r;
}

struct Events {
  int started = 0, ended = 0, dropped = 0;
};

Events feed(DemoSplitter& s, const Recording& r, std::size_t from = 0, std::size_t to = SIZE_MAX) {
  Events e;
  for (std::size_t i = from; i < r.t.size() && i < to; ++i) {
    switch (s.push(r.t[i], &r.x[2 * i])) {
      case SplitEvent::started: ++e.started; break;
      case SplitEvent::ended: ++e.ended; break;
      case SplitEvent::dropped: ++e.dropped; break;
      case SplitEvent::none: break;
    }
  }
  return e;
}

double coord(const roam_host::Demonstration& d, std::size_t i, int c) { return d.position[2 * i + std::size_t(c)]; }
double first_x(const roam_host::Demonstration& d) { return coord(d, 0, 0); }
double last_x(const roam_host::Demonstration& d) { return coord(d, d.size() - 1, 0); }

}  // namespace

TEST_CASE("splitter: one move between rests is one demonstration, from its start to its end") {
  // rest 1 s at 0, 2 s to (10, 0) (peak 9.4 units/s), rest 2 s
  const Recording r = record({{{0, 0}, {0, 0}, 0, 1.0}, {{0, 0}, {10, 0}, 2.0, 0}, {{10, 0}, {10, 0}, 0, 2.0}});
  DemoSplitter s(config_2d());
  const Events e = feed(s, r);
  CHECK(e.started == 1);
  CHECK(e.ended == 1);
  CHECK(e.dropped == 0);
  REQUIRE(s.demos().size() == 1);
  const roam_host::Demonstration& d = s.demos()[0];
  // Begins at the last resting sample before the start (within rest_speed · window of 0), ends
  // at the first rest sample within rest_speed · window of where it rested.
  CHECK(std::fabs(first_x(d)) <= 0.05);
  CHECK(std::fabs(last_x(d) - 10.0) <= 0.05);
  CHECK(d.t.front() == 0.0);
  // The move lasts 2 s; the speed window and the thresholds cut little off either end.
  const double duration = d.t.back();
  CHECK(duration > 1.6);
  CHECK(duration < 2.3);
  CHECK(d.size() == std::size_t(std::lround(duration / kDt)) + 1);
  CHECK(s.start_times_s()[0] > 0.9);
  CHECK(s.start_times_s()[0] < 1.2);
  CHECK(roam_host::path_length(d, 2) == doctest::Approx(10.0).epsilon(0.01));
  CHECK_FALSE(s.in_demo());
}

TEST_CASE("splitter: the start threshold — slower motion is never a demonstration") {
  // 10 units in 20 s (peak 0.94 units/s) stays under start_speed 1
  const Recording r = record({{{0, 0}, {0, 0}, 0, 0.5}, {{0, 0}, {10, 0}, 20.0, 0}, {{10, 0}, {10, 0}, 0, 1.0}});
  DemoSplitter s(config_2d(1.0));
  const Events e = feed(s, r);
  CHECK(e.started == 0);
  CHECK(s.demos().empty());
  // The same recording with a lower threshold is one demonstration.
  DemoSplitter low(config_2d(0.5));
  feed(low, r);
  CHECK(low.demos().size() == 1);
}

TEST_CASE("splitter: the rest threshold — slowing below the start speed (but above the rest speed) continues") {
  // fast, then slow at 0.7 units/s for 2 s (between rest 0.5 and start 1.0), then fast again
  Recording r = record({{{0, 0}, {0, 0}, 0, 1.0}, {{0, 0}, {5, 0}, 1.0, 0}});
  double t = r.t.back() + kDt;
  double x = r.x[r.x.size() - 2];
  for (int i = 0; i < 200; ++i, t += kDt) {
    x += 0.7 * kDt;
    r.t.push_back(t);
    r.x.push_back(x);
    r.x.push_back(0.0);
  }
  const Recording tail = record({{{x, 0}, {x + 5, 0}, 1.0, 0}, {{x + 5, 0}, {x + 5, 0}, 0, 2.0}});
  for (std::size_t i = 0; i < tail.t.size(); ++i) {
    r.t.push_back(t + tail.t[i]);
    r.x.push_back(tail.x[2 * i]);
    r.x.push_back(tail.x[2 * i + 1]);
  }
  DemoSplitter s(config_2d());
  const Events e = feed(s, r);
  CHECK(e.started == 1);
  REQUIRE(s.demos().size() == 1);
  CHECK(std::fabs(last_x(s.demos()[0]) - (x + 5)) <= 0.05);
}

TEST_CASE("splitter: a pause shorter than rest_s is inside the demonstration, a longer one ends it") {
  for (const double pause_s : {0.3, 0.8}) {
    CAPTURE(pause_s);
    const Recording r = record({{{0, 0}, {0, 0}, 0, 1.0},
                                {{0, 0}, {5, 0}, 1.0, 0},
                                {{5, 0}, {5, 0}, 0, pause_s},
                                {{5, 0}, {5, 5}, 1.0, 0},
                                {{5, 5}, {5, 5}, 0, 1.0}});
    DemoSplitter s(config_2d());
    feed(s, r);
    if (pause_s < 0.5) {
      REQUIRE(s.demos().size() == 1);
      CHECK(std::fabs(coord(s.demos()[0], s.demos()[0].size() - 1, 1) - 5.0) <= 0.05);
    } else {
      REQUIRE(s.demos().size() == 2);
      CHECK(std::fabs(last_x(s.demos()[0]) - 5.0) <= 0.05);
      CHECK(std::fabs(coord(s.demos()[1], 0, 1)) <= 0.05);       // the second starts at (5, 0)
      CHECK(std::fabs(coord(s.demos()[1], s.demos()[1].size() - 1, 1) - 5.0) <= 0.05);
    }
  }
}

TEST_CASE("splitter: the rest tail is trimmed — the demonstration ends where the tool stopped, not rest_s later") {
  const Recording r = record({{{0, 0}, {0, 0}, 0, 1.0}, {{0, 0}, {10, 0}, 2.0, 0}, {{10, 0}, {10, 0}, 0, 3.0}});
  for (const double rest_s : {0.3, 0.5, 2.0}) {
    CAPTURE(rest_s);
    SplitterConfig c = config_2d();
    c.rest_s = rest_s;
    DemoSplitter s(c);
    feed(s, r);
    REQUIRE(s.demos().size() == 1);
    const roam_host::Demonstration& d = s.demos()[0];
    // the move ends at 3.0 s: the last sample is no later than a window after it
    CHECK(s.start_times_s()[0] + d.t.back() <= 3.0 + 0.1 + 1e-9);
    CHECK(std::fabs(last_x(d) - 10.0) <= 0.05);
    // every kept sample after the first half is still moving or just arrived: no long rest
    std::size_t at_rest = 0;
    for (std::size_t i = 1; i < d.size(); ++i) at_rest += coord(d, i, 0) == coord(d, i - 1, 0);
    CHECK(at_rest <= 1);
  }
}

TEST_CASE("splitter: sensor noise neither starts demonstrations nor splits one") {
  // σ = 0.01 units (a speed noise of about 0.14 units/s over the 0.1 s window), rests of 3 s
  const Recording quiet = record({{{0, 0}, {0, 0}, 0, 10.0}}, 0.01, 7);
  DemoSplitter s(config_2d());
  CHECK(feed(s, quiet).started == 0);
  CHECK(s.demos().empty());

  const Recording r = record({{{0, 0}, {0, 0}, 0, 3.0}, {{0, 0}, {10, 0}, 2.0, 0}, {{10, 0}, {10, 0}, 0, 3.0},
                              {{10, 0}, {0, 5}, 2.0, 0}, {{0, 5}, {0, 5}, 0, 3.0}},
                             0.01, 11);
  DemoSplitter n(config_2d());
  const Events e = feed(n, r);
  CHECK(e.dropped == 0);
  REQUIRE(n.demos().size() == 2);
  CHECK(std::fabs(first_x(n.demos()[0])) <= 0.1);
  CHECK(std::fabs(last_x(n.demos()[0]) - 10.0) <= 0.1);
  CHECK(std::fabs(last_x(n.demos()[1])) <= 0.1);
  CHECK(std::fabs(coord(n.demos()[1], n.demos()[1].size() - 1, 1) - 5.0) <= 0.1);
  for (const auto& d : n.demos()) {
    CHECK(d.t.back() > 1.5);
    CHECK(d.t.back() < 2.4);
  }
}

TEST_CASE("splitter: a glitch (one bad sample) or a jump starts a motion that is dropped as too short") {
  Recording r = record({{{0, 0}, {0, 0}, 0, 2.0}});
  r.x[2 * 100] = 3.0;  // one sample 3 units off: 30 units/s over the window
  DemoSplitter s(config_2d());
  const Events e = feed(s, r);
  CHECK(e.started >= 1);
  CHECK(e.dropped == e.started);
  CHECK(s.demos().empty());
  CHECK(s.dropped_count() == std::size_t(e.started));
  CHECK(s.last_dropped_duration_s() < 0.5);

  // the positions jump to another place (a hand lifting the arm elsewhere, a played pause)
  const Recording j = record({{{0, 0}, {0, 0}, 0, 1.0}, {{7, 7}, {7, 7}, 0, 2.0}});
  DemoSplitter js(config_2d());
  const Events je = feed(js, j);
  CHECK(je.started == 1);
  CHECK(je.dropped == 1);
  CHECK(js.demos().empty());
}

TEST_CASE("splitter: --demos N stops after N demonstrations") {
  std::vector<Piece> pieces = {{{0, 0}, {0, 0}, 0, 1.0}};
  for (int k = 0; k < 4; ++k) {
    const double a = k % 2 == 0 ? 0.0 : 10.0;
    pieces.push_back({{a, 0}, {10 - a, 0}, 1.0, 0});
    pieces.push_back({{10 - a, 0}, {10 - a, 0}, 0, 1.0});
  }
  const Recording r = record(pieces);
  SplitterConfig c = config_2d();
  c.max_demos = 2;
  DemoSplitter s(c);
  const Events e = feed(s, r);
  CHECK(e.ended == 2);
  CHECK(s.done());
  CHECK(s.demos().size() == 2);
  CHECK(s.push(1e6, r.x.data()) == SplitEvent::none);  // ignored, whatever it is
  CHECK(s.finish() == SplitEvent::none);
  // without the limit: all four
  DemoSplitter all(config_2d());
  feed(all, r);
  CHECK(all.demos().size() == 4);
  CHECK_FALSE(all.done());
}

TEST_CASE("splitter: a recording stopped mid-demonstration (SIGINT) keeps it if it is long enough") {
  const Recording r = record({{{0, 0}, {0, 0}, 0, 1.0}, {{0, 0}, {10, 0}, 2.0, 0}, {{10, 0}, {10, 0}, 0, 2.0}});
  SUBCASE("stopped while moving, 1.5 s in: every sample kept") {
    DemoSplitter s(config_2d());
    feed(s, r, 0, 250);  // up to t = 2.49 s
    REQUIRE(s.in_demo());
    CHECK(s.finish() == SplitEvent::ended);
    REQUIRE(s.demos().size() == 1);
    CHECK(s.start_times_s()[0] + s.demos()[0].t.back() == doctest::Approx(2.49));
    CHECK(last_x(s.demos()[0]) == doctest::Approx(r.x[2 * 249]));
    CHECK_FALSE(s.in_demo());
  }
  SUBCASE("stopped resting, before rest_s: the rest is trimmed as at a normal end") {
    DemoSplitter s(config_2d());
    feed(s, r, 0, 320);  // the move ended at 3.0 s; 0.2 s of rest
    REQUIRE(s.in_demo());
    CHECK(s.finish() == SplitEvent::ended);
    REQUIRE(s.demos().size() == 1);
    CHECK(std::fabs(last_x(s.demos()[0]) - 10.0) <= 0.05);
    CHECK(s.start_times_s()[0] + s.demos()[0].t.back() <= 3.1 + 1e-9);
  }
  SUBCASE("stopped 0.3 s after the start: too short, dropped") {
    DemoSplitter s(config_2d());
    feed(s, r, 0, 140);
    REQUIRE(s.in_demo());
    CHECK(s.finish() == SplitEvent::dropped);
    CHECK(s.demos().empty());
  }
  SUBCASE("stopped at rest: nothing in progress") {
    DemoSplitter s(config_2d());
    feed(s, r, 0, 50);
    CHECK(s.finish() == SplitEvent::none);
  }
}

TEST_CASE("splitter: 3D positions") {
  SplitterConfig c = config_2d();
  c.dimension = 3;
  DemoSplitter s(c);
  double t = 0;
  std::vector<double> x(3, 0.0);
  for (int i = 0; i < 100; ++i, t += kDt) s.push(t, x.data());
  for (int i = 0; i <= 200; ++i, t += kDt) {
    const double m = min_jerk(i / 200.0);
    x = {3 * m, 4 * m, 12 * m};  // 13 units
    s.push(t, x.data());
  }
  for (int i = 0; i < 100; ++i, t += kDt) s.push(t, x.data());
  REQUIRE(s.demos().size() == 1);
  CHECK(s.demos()[0].position.size() == 3 * s.demos()[0].size());
  CHECK(roam_host::path_length(s.demos()[0], 3) == doctest::Approx(13.0).epsilon(0.01));
}

TEST_CASE("splitter: bad configurations and samples are errors naming the field") {
  const auto error_of = [](SplitterConfig c) { return roam_test::error_of([&] { DemoSplitter s(c); }); };
  SplitterConfig c = config_2d();
  c.dimension = 4;
  CHECK(roam_test::contains(error_of(c), "dimension: must be 2 or 3"));
  c = config_2d();
  c.start_speed = 0;
  CHECK(roam_test::contains(error_of(c), "start_speed: must be finite and > 0"));
  c = config_2d();
  c.rest_speed = 2.0;  // above start_speed 1
  CHECK(roam_test::contains(error_of(c), "rest_speed: must be finite, >= 0 and <= start_speed"));
  c = config_2d();
  c.rest_s = std::nan("");
  CHECK(roam_test::contains(error_of(c), "rest_s: must be finite and > 0"));
  c = config_2d();
  c.window_s = 2.0;  // beyond max_preroll_s
  CHECK(roam_test::contains(error_of(c), "max_preroll_s: must be finite and >= window_s"));
  c = config_2d();
  c.max_demos = -1;
  CHECK(roam_test::contains(error_of(c), "max_demos: must be >= 0"));

  DemoSplitter s(config_2d());
  const double x[2] = {0, 0};
  const double bad[2] = {0, std::nan("")};
  s.push(1.0, x);
  CHECK(roam_test::contains(roam_test::error_of([&] { s.push(1.0, x); }), "sample times must increase"));
  CHECK(roam_test::contains(roam_test::error_of([&] { s.push(2.0, bad); }), "positions must be finite"));
}

TEST_CASE("recorded demonstrations as CSV: what roam learn --csv reads, positions exact") {
  const Recording r = record({{{0, 0}, {0, 0}, 0, 1.0}, {{0, 0}, {10, 3}, 2.0, 0}, {{10, 3}, {10, 3}, 0, 1.0},
                              {{10, 3}, {0.1, 1.0 / 3.0}, 2.0, 0}, {{0.1, 1.0 / 3.0}, {0.1, 1.0 / 3.0}, 0, 1.0}});
  DemoSplitter s(config_2d());
  feed(s, r);
  REQUIRE(s.demos().size() == 2);
  roam_host::DemonstrationSet set;
  set.dimension = 2;
  set.demos = s.demos();
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "roam_test_recorded_demos.csv";
  roam_host::write_demonstration_csv(file.string(), set);
  const roam_host::DemonstrationSet back = roam_host::load_demonstration_csv(file.string(), 1);
  REQUIRE(back.demos.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(back.demos[k].t == set.demos[k].t);
    CHECK(back.demos[k].position == set.demos[k].position);  // %.17g: bit for bit
    // the learner's velocities: forward differences, the last sample at rest
    const auto& v = back.demos[k].velocity;
    const auto& p = back.demos[k].position;
    const auto& t = back.demos[k].t;
    CHECK(v[0] == doctest::Approx((p[2] - p[0]) / (t[1] - t[0])));
    CHECK(v[v.size() - 1] == 0.0);
  }
  std::filesystem::remove(file);
  // a set that cannot be written is an error, and nothing is written
  roam_host::DemonstrationSet bad = set;
  bad.demos[1].t.resize(1);
  bad.demos[1].position.resize(2);
  CHECK(roam_test::contains(roam_test::error_of([&] { roam_host::write_demonstration_csv(file.string(), bad); }),
                            "demo 2: needs at least 2 samples"));
  CHECK_FALSE(std::filesystem::exists(file));
}

// ---- the player (roam_demonstrations/demo_player.hpp) -------------------------------------------

namespace {

roam_host::DemonstrationSet three_demos() {
  roam_host::DemonstrationSet set;
  set.dimension = 2;
  set.source = "three.csv";
  const double ends[3][4] = {{-30, 10, 0, 0}, {-20, -25, 0, 0}, {10, -30, 0, 0}};
  const double durations[3] = {2.0, 2.5, 1.5};
  for (int k = 0; k < 3; ++k) {
    roam_host::Demonstration d;
    const int n = int(std::lround(durations[k] / kDt));
    for (int i = 0; i <= n; ++i) {
      const double s = min_jerk(double(i) / n);
      d.t.push_back(5.0 + i * kDt);  // a file's times need not start at 0
      d.position.push_back(ends[k][0] + s * (ends[k][2] - ends[k][0]));
      d.position.push_back(ends[k][1] + s * (ends[k][3] - ends[k][1]));
    }
    set.demos.push_back(d);
  }
  return set;
}

}  // namespace

TEST_CASE("player: the schedule — delay, each demonstration at its own times, pauses with the jump in the middle") {
  const roam_host::DemonstrationSet set = three_demos();
  const roam_host::DemoPlayer play(set, {1.5, 1.0});
  REQUIRE(play.count() == 3);
  CHECK(play.start_s(0) == 1.5);
  CHECK(play.end_s(0) == doctest::Approx(3.5));
  CHECK(play.start_s(1) == doctest::Approx(4.5));
  CHECK(play.end_s(2) == doctest::Approx(4.5 + 2.5 + 1.0 + 1.5));
  double x[2], v[2];
  int k = -1;
  CHECK(play.at(0.0, x, v, &k) == roam_host::PlayPhase::waiting);
  CHECK(k == 0);
  CHECK(x[0] == -30.0);
  CHECK(v[0] == 0.0);
  CHECK(play.at(2.5, x, v, &k) == roam_host::PlayPhase::playing);  // the middle of demo 0
  CHECK(x[0] == doctest::Approx(-15.0));
  CHECK(v[0] > 20.0);  // min-jerk peak 1.875 · 30 / 2
  CHECK(play.at(2.505, x, v, &k) == roam_host::PlayPhase::playing);  // between samples: linear
  CHECK(x[0] == doctest::Approx(0.5 * (set.demos[0].position[200] + set.demos[0].position[202])));
  CHECK(play.at(3.9, x, v, &k) == roam_host::PlayPhase::pausing);
  CHECK(k == 0);
  CHECK(x[0] == 0.0);
  CHECK(play.at(4.1, x, v, &k) == roam_host::PlayPhase::pausing);
  CHECK(x[0] == -20.0);  // lifted back to the next start
  CHECK(x[1] == -25.0);
  CHECK(v[1] == 0.0);
  CHECK(play.at(4.6, x, v, &k) == roam_host::PlayPhase::playing);
  CHECK(k == 1);
  CHECK(play.at(100.0, x, v, &k) == roam_host::PlayPhase::done);
  CHECK(k == 2);
  CHECK(x[0] == 0.0);
  CHECK(x[1] == 0.0);
  roam_host::DemonstrationSet empty;
  CHECK(roam_test::contains(roam_test::error_of([&] { roam_host::DemoPlayer p(empty, {}); }), "no demonstrations"));
  CHECK(roam_test::contains(roam_test::error_of([&] { roam_host::DemoPlayer p(set, {-1.0, 1.0}); }), "start delay"));
}

TEST_CASE("player → splitter: playing demonstrations and recording them at 100 Hz gives them back") {
  const roam_host::DemonstrationSet set = three_demos();
  const roam_host::DemoPlayer play(set, {1.5, 1.0});
  SplitterConfig c = config_2d(3.0);
  DemoSplitter split(c);
  double x[2], v[2];
  int k = 0;
  for (double t = 0.0; t < play.end_s(2) + 2.0; t += kDt) {
    play.at(t, x, v, &k);
    split.push(t, x);
  }
  split.finish();
  REQUIRE(split.demos().size() == 3);
  CHECK(split.dropped_count() == 2);  // the two lifts back to a start
  for (int i = 0; i < 3; ++i) {
    CAPTURE(i);
    const roam_host::Demonstration& got = split.demos()[std::size_t(i)];
    const roam_host::Demonstration& want = set.demos[std::size_t(i)];
    const double played_s = want.t.back() - want.t.front();
    CHECK(got.t.back() > 0.85 * played_s);
    CHECK(got.t.back() < played_s + 0.15);
    CHECK(std::fabs(coord(got, 0, 0) - want.position[0]) <= 0.2);
    CHECK(std::fabs(coord(got, 0, 1) - want.position[1]) <= 0.2);
    CHECK(std::fabs(last_x(got)) <= 0.2);
    CHECK(std::fabs(coord(got, got.size() - 1, 1)) <= 0.2);
  }
}
