// The e-ink update policy: sequences of frames (a turn, idle, refreshes, animation off) and
// invariants checked against a per-pixel model of the panel over random sequences.
#include <gtest/gtest.h>

#include <vector>

#include "eink/eink.h"

namespace folio::test {
namespace update_policy_test {  // its own: the test binary compiles its files together
namespace {

using eink::FrameInput;
using eink::Levels;
using eink::PolicyOptions;
using eink::Update;
using eink::UpdateKind;
using eink::UpdatePolicy;

PolicyOptions opts(int w = 200, int h = 100) {
  PolicyOptions o;
  o.width = w;
  o.height = h;
  return o;
}
FrameInput still(Rect damage = {}) { return {false, damage, false, false}; }
FrameInput moving(Rect damage) { return {true, damage, false, false}; }

bool contains(const Rect& outer, const Rect& inner) {
  return inner.empty() || outer.intersected(inner) == inner;
}

// A page sweeping from x = 10 to x = 150 in 8 frames, 20 px wide.
std::vector<Rect> sweep() {
  std::vector<Rect> r;
  for (int i = 0; i < 8; ++i) r.push_back({10 + 20 * i, 30, 20, 40});
  return r;
}

TEST(UpdatePolicy, FirstFrameIsAFullRefreshThenNothingWhileNothingChanges) {
  UpdatePolicy p(opts());
  const Update first = p.next(still());
  EXPECT_EQ(first.kind, UpdateKind::kFullRefresh);
  EXPECT_TRUE(first.draw);
  EXPECT_EQ(first.region, (Rect{0, 0, 200, 100}));
  EXPECT_EQ(first.levels, Levels::kGray16);
  for (int i = 0; i < 100; ++i) {
    const Update u = p.next(still());
    EXPECT_FALSE(u.draw);
    EXPECT_EQ(u.kind, UpdateKind::kNone);
    EXPECT_TRUE(u.region.empty());
  }
}

TEST(UpdatePolicy, ATurnIsFastMonoFramesThenOneGray16UpdateOfAllThatMoved) {
  UpdatePolicy p(opts());
  p.next(still());
  Rect all_moved, previous;
  for (const Rect& d : sweep()) {
    const Update u = p.next(moving(d));
    ASSERT_EQ(u.kind, UpdateKind::kFast);
    EXPECT_EQ(u.levels, Levels::kMono);
    EXPECT_TRUE(contains(u.region, d)) << "where the page is now";
    EXPECT_TRUE(contains(u.region, previous)) << "and where it was (to erase it there)";
    EXPECT_EQ(u.region, d.united(previous)) << "and no more";
    previous = d;
    all_moved = all_moved.united(d);
  }
  const Update rest = p.next({false, {}, true, false});
  EXPECT_EQ(rest.kind, UpdateKind::kRest);
  EXPECT_EQ(rest.levels, Levels::kGray16);
  EXPECT_EQ(rest.region, all_moved);
  EXPECT_EQ(rest.region, (Rect{10, 30, 160, 40}));
  EXPECT_EQ(p.turnsSinceFullRefresh(), 1);
  EXPECT_FALSE(p.next(still()).draw) << "exactly one rest update";
}

TEST(UpdatePolicy, FullRefreshEveryNTurns) {
  PolicyOptions o = opts();
  o.full_refresh_every = 3;
  UpdatePolicy p(o);
  p.next(still());
  std::vector<UpdateKind> rests;
  for (int turn = 0; turn < 7; ++turn) {
    for (const Rect& d : sweep()) p.next(moving(d));
    // The turn completes on the last moving frame; the panel updates when motion stops.
    p.next({true, {150, 30, 20, 40}, true, false});
    const Update u = p.next(still());
    rests.push_back(u.kind);
    if (u.kind == UpdateKind::kFullRefresh) {
      EXPECT_EQ(u.region, (Rect{0, 0, 200, 100}));
    }
  }
  const std::vector<UpdateKind> expected = {UpdateKind::kRest, UpdateKind::kRest, UpdateKind::kFullRefresh,
                                            UpdateKind::kRest, UpdateKind::kRest, UpdateKind::kFullRefresh,
                                            UpdateKind::kRest};
  EXPECT_EQ(rests, expected);
  EXPECT_EQ(p.turnsSinceFullRefresh(), 1);
}

TEST(UpdatePolicy, NeverFullRefreshWhenNIsZeroExceptOnRequest) {
  PolicyOptions o = opts();
  o.full_refresh_every = 0;
  UpdatePolicy p(o);
  p.next(still());
  for (int turn = 0; turn < 20; ++turn) {
    p.next({true, {0, 0, 10, 10}, true, false});
    EXPECT_EQ(p.next(still()).kind, UpdateKind::kRest);
  }
  EXPECT_EQ(p.next({false, {}, false, true}).kind, UpdateKind::kFullRefresh);
  EXPECT_EQ(p.turnsSinceFullRefresh(), 0);
}

TEST(UpdatePolicy, RefreshRequestIsImmediateWhenStillAndWaitsForRestWhenMoving) {
  UpdatePolicy p(opts());
  p.next(still());
  const Update now = p.next({false, {}, false, true});
  EXPECT_EQ(now.kind, UpdateKind::kFullRefresh);
  EXPECT_FALSE(p.next(still()).draw);

  p.next(moving({0, 0, 10, 10}));
  p.requestRefresh();
  EXPECT_EQ(p.next(moving({10, 0, 10, 10})).kind, UpdateKind::kFast) << "no flashing mid-motion";
  const Update at_rest = p.next(still());
  EXPECT_EQ(at_rest.kind, UpdateKind::kFullRefresh);
  EXPECT_FALSE(p.next(still()).draw) << "the full refresh covered what moved";
}

TEST(UpdatePolicy, AnimationOffShowsOnlyTheResult) {
  PolicyOptions o = opts();
  o.animate = false;
  UpdatePolicy p(o);
  p.next(still());
  Rect all_moved;
  for (const Rect& d : sweep()) {
    EXPECT_FALSE(p.next(moving(d)).draw);
    all_moved = all_moved.united(d);
  }
  const Update u = p.next(still());
  EXPECT_EQ(u.kind, UpdateKind::kRest);
  EXPECT_EQ(u.region, all_moved);
  EXPECT_EQ(u.levels, Levels::kGray16);
}

TEST(UpdatePolicy, FastFrameEveryKthFrameCarriesTheSkippedDamage) {
  PolicyOptions o = opts();
  o.fast_frame_every = 3;
  UpdatePolicy p(o);
  p.next(still());
  const std::vector<Rect> d = sweep();
  std::vector<int> drawn;
  Rect since_drawn;
  for (int i = 0; i < static_cast<int>(d.size()); ++i) {
    since_drawn = since_drawn.united(d[i]);
    const Update u = p.next(moving(d[i]));
    if (!u.draw) continue;
    drawn.push_back(i);
    EXPECT_TRUE(contains(u.region, since_drawn)) << "frame " << i;
    since_drawn = {};
  }
  EXPECT_EQ(drawn, (std::vector<int>{0, 3, 6}));
}

TEST(UpdatePolicy, StillChangeIsARestUpdateOfThatRect) {
  UpdatePolicy p(opts());
  p.next(still());
  const Update u = p.next(still({40, 10, 30, 20}));
  EXPECT_EQ(u.kind, UpdateKind::kRest);
  EXPECT_EQ(u.region, (Rect{40, 10, 30, 20}));
}

TEST(UpdatePolicy, MonoRestLevelsAndDamageClippedToTheDisplay) {
  PolicyOptions o = opts();
  o.rest_levels = Levels::kMono;
  UpdatePolicy p(o);
  EXPECT_EQ(p.next(still()).levels, Levels::kMono);
  const Update f = p.next(moving({-50, 90, 100, 100}));
  EXPECT_EQ(f.region, (Rect{0, 90, 50, 10}));
  const Update r = p.next(still());
  EXPECT_EQ(r.levels, Levels::kMono);
  EXPECT_EQ(r.region, (Rect{0, 90, 50, 10}));
  EXPECT_FALSE(p.next(moving({300, 300, 10, 10})).draw) << "motion off screen draws nothing";
}

TEST(UpdatePolicy, BadOptionsThrow) {
  PolicyOptions o = opts();
  o.width = 0;
  EXPECT_THROW(UpdatePolicy{o}, std::invalid_argument);
  o = opts();
  o.full_refresh_every = -1;
  EXPECT_THROW(UpdatePolicy{o}, std::invalid_argument);
  o = opts();
  o.fast_frame_every = 0;
  EXPECT_THROW(UpdatePolicy{o}, std::invalid_argument);
  o = opts();
  o.rest_levels = static_cast<Levels>(4);
  EXPECT_THROW(UpdatePolicy{o}, std::invalid_argument);
}

// A model panel, one state per pixel: what it shows is either current at full fidelity, current in
// 2 levels (after a fast frame) or stale (changed since last drawn). Over random frame sequences:
// a drawn region only ever makes pixels current; after every still frame no pixel is stale or left
// in 2 levels; with animation on and fast_frame_every = 1 no damaged pixel waits for a later frame.
TEST(UpdatePolicy, RandomSequencesLeaveNoStaleOrTwoLevelPixelAtRest) {
  enum Px : unsigned char { kCurrent, kMonoCurrent, kStale };
  const int w = 48, h = 32;
  unsigned rng = 12345;
  auto rnd = [&](int n) {
    rng = rng * 1103515245u + 12345u;
    return static_cast<int>((rng >> 16) % static_cast<unsigned>(n));
  };
  for (int run = 0; run < 60; ++run) {
    PolicyOptions o = opts(w, h);
    o.animate = run % 3 != 0;
    o.fast_frame_every = 1 + run % 4;
    o.full_refresh_every = run % 5;
    UpdatePolicy p(o);
    std::vector<Px> panel(w * h, kStale);
    for (int frame = 0; frame < 200; ++frame) {
      FrameInput in;
      in.moving = rnd(4) != 0 && frame % 37 < 30;
      if (rnd(3)) in.damage = {rnd(w + 20) - 10, rnd(h + 20) - 10, rnd(20), rnd(20)};
      in.turn_completed = rnd(10) == 0;
      in.refresh_requested = rnd(50) == 0;
      const Rect dmg = in.damage.intersected({0, 0, w, h});
      for (int y = dmg.y; y < dmg.bottom(); ++y)
        for (int x = dmg.x; x < dmg.right(); ++x) panel[y * w + x] = kStale;
      const Update u = p.next(in);
      ASSERT_EQ(u.draw, u.kind != UpdateKind::kNone);
      ASSERT_TRUE(contains({0, 0, w, h}, u.region));
      if (u.kind == UpdateKind::kFast) {
        ASSERT_EQ(u.levels, Levels::kMono);
      }
      for (int y = u.region.y; y < u.region.bottom(); ++y)
        for (int x = u.region.x; x < u.region.right(); ++x)
          panel[y * w + x] = u.kind == UpdateKind::kFast ? kMonoCurrent : kCurrent;
      if (o.animate && o.fast_frame_every == 1 && frame > 0) {
        for (int i = 0; i < w * h; ++i) ASSERT_NE(panel[i], kStale) << "run " << run << " frame " << frame;
      }
      if (!in.moving) {
        for (int i = 0; i < w * h; ++i)
          ASSERT_EQ(panel[i], kCurrent) << "run " << run << " frame " << frame << " pixel " << i;
      }
    }
  }
}

}  // namespace
}  // namespace update_policy_test
}  // namespace folio::test
