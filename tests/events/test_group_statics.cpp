// group_in_balance (events/group_statics.hpp), the joint equilibrium of a sleep group, on
// configurations whose answer is known by hand: one disk on a floor, on an incline (it rolls at
// any friction), under a wedge (held only by friction's squeeze), and two disks, one resting on
// the other and on a wall, that each stand when tested alone but together only from mu = 1; and
// pile_imbalance, the least residual forces that hold a pile, on the same kind of cases.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "events/group_statics.hpp"

namespace clogsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Vec2 kUp(0.0, 1.0);

Vec2 at_degrees(double deg) {
  return Vec2(std::cos(deg * kPi / 180.0), std::sin(deg * kPi / 180.0));
}

TEST(GroupStatics, ADiskOnAFloorStandsWithOrWithoutFriction) {
  for (double mu : {0.0, 0.5})
    EXPECT_TRUE(group_in_balance({{0, -1, kUp}}, {1.0}, kUp, mu, 0.0)) << mu;
  EXPECT_FALSE(group_in_balance({}, {1.0}, kUp, 0.5, 0.0));  // nothing holds it
}

// On one contact tilted by theta the tangential force that stops sliding also turns the disk: no
// friction holds it (it rolls), unless tan(theta) is within the tilt tolerance, which holds at
// any friction (mu = 0 included) and under any load (a heavy disk on a light one).
TEST(GroupStatics, ADiskOnAnInclineRollsAtAnyFriction) {
  for (double mu : {0.5, 10.0})
    EXPECT_FALSE(group_in_balance({{0, -1, at_degrees(80.0)}}, {1.0}, kUp, mu, 0.0)) << mu;
  const double tilt = std::tan(1e-4);
  const Vec2 slightly(-std::sin(5e-5), std::cos(5e-5)), more(-std::sin(2e-4), std::cos(2e-4));
  for (double mu : {0.0, 0.5}) {
    EXPECT_TRUE(group_in_balance({{0, -1, slightly}}, {1.0}, kUp, mu, tilt)) << mu;
    EXPECT_FALSE(group_in_balance({{0, -1, slightly}}, {1.0}, kUp, mu, 0.0)) << mu;
    EXPECT_FALSE(group_in_balance({{0, -1, more}}, {1.0}, kUp, mu, tilt)) << mu;
    // Disk 1 (weight 4) on disk 0 (weight 1, on a floor), their contact tilted by 5e-5.
    const std::vector<StaticContact> stack{{0, -1, kUp}, {1, 0, slightly}};
    EXPECT_TRUE(group_in_balance(stack, {1.0, 4.0}, kUp, mu, tilt)) << mu;
    EXPECT_FALSE(group_in_balance(stack, {1.0, 4.0}, kUp, mu, 0.0)) << mu;
  }
}

// Contacts above the centre, normals at -10 and 190 degrees (160 apart): friction cones of half
// angle atan mu >= 10 degrees hold opposite directions, and a squeeze balances the weight (rigid
// bodies: the same answer as the engine's pair test with edmd.wedge_friction = true). Without
// friction, or with normals at -30 and 210 degrees (120 apart, cones of 26.6 degrees that point
// only downwards at mu = 0.5), nothing holds it.
TEST(GroupStatics, AWedgeAboveTheCentreHoldsOnlyByFriction) {
  const std::vector<StaticContact> narrow{{0, -1, at_degrees(-10.0)}, {0, -1, at_degrees(190.0)}};
  EXPECT_TRUE(group_in_balance(narrow, {1.0}, kUp, 0.5, 0.0));
  EXPECT_TRUE(group_in_balance(narrow, {1.0}, kUp, 0.18, 0.0));   // atan 0.18 = 10.2 degrees
  EXPECT_FALSE(group_in_balance(narrow, {1.0}, kUp, 0.17, 0.0));  // atan 0.17 = 9.6 degrees
  EXPECT_FALSE(group_in_balance(narrow, {1.0}, kUp, 0.0, 0.0));
  const std::vector<StaticContact> wide{{0, -1, at_degrees(-30.0)}, {0, -1, at_degrees(210.0)}};
  EXPECT_FALSE(group_in_balance(wide, {1.0}, kUp, 0.5, 0.0));
  // A V pocket (the same normals upside down) holds without friction.
  const std::vector<StaticContact> pocket{{0, -1, at_degrees(30.0)}, {0, -1, at_degrees(150.0)}};
  EXPECT_TRUE(group_in_balance(pocket, {1.0}, kUp, 0.0, 0.0));
}

// Disk 0 on a floor; disk 1 on disk 0, the line of centres 30 degrees from the vertical, and
// against a wall on its right. Alone, each stands (0 on the floor; 1 on 0 and the wall, without
// friction). Together, 1 pushes 0 sideways. The six balance equations fix the six forces (unit
// weights; worked by hand, checked with scipy's linprog): at the wall |T_w| = N_w = 0.2113, so
// the pair stands exactly for mu >= 1 (the disk-disk contact needs mu >= 0.268, the floor
// 0.118). A wall on the left of disk 0 holds it at any friction.
TEST(GroupStatics, TwoDisksThatStandAloneButNotTogether) {
  const std::vector<StaticContact> pair{
      {0, -1, kUp}, {1, 0, at_degrees(60.0)}, {1, -1, Vec2(-1.0, 0.0)}};
  const std::vector<double> weight{1.0, 1.0};
  EXPECT_TRUE(group_in_balance({{1, -1, at_degrees(60.0)}, {1, -1, Vec2(-1.0, 0.0)}}, {0.0, 1.0},
                               kUp, 0.0, 0.0));  // disk 1 on its own, disk 0 held in place
  for (double mu : {0.0, 0.5, 0.99})
    EXPECT_FALSE(group_in_balance(pair, weight, kUp, mu, 0.0)) << mu;
  for (double mu : {1.01, 2.0}) EXPECT_TRUE(group_in_balance(pair, weight, kUp, mu, 0.0)) << mu;
  std::vector<StaticContact> boxed = pair;
  boxed.push_back({0, -1, Vec2(1.0, 0.0)});
  for (double mu : {0.0, 0.5}) EXPECT_TRUE(group_in_balance(boxed, weight, kUp, mu, 0.0)) << mu;
  // The roles of a and b at a contact are interchangeable: the normal then points the other way.
  std::vector<StaticContact> swapped = pair;
  swapped[1] = {0, 1, -at_degrees(60.0)};
  EXPECT_FALSE(group_in_balance(swapped, weight, kUp, 0.99, 0.0));
  EXPECT_TRUE(group_in_balance(swapped, weight, kUp, 1.01, 0.0));
  // A rolling resistance (the torque tolerance tilt) holds it too: at mu = 0.5 from tilt = 0.03620
  // on (bisection with scipy's linprog, HiGHS), the class 1e-2 to 1e-1 of the balance audit.
  EXPECT_FALSE(group_in_balance(pair, weight, kUp, 0.5, 0.0358));
  EXPECT_TRUE(group_in_balance(pair, weight, kUp, 0.5, 0.0366));
}

// pile_imbalance: the least residual (L1) that holds a pile. A disk on a floor needs none; one
// with no contact needs its whole weight. On one contact tilted by 10 degrees, with friction
// (mu = 0.5 > tan 10) the contact can balance the forces exactly and only the torque of the
// tangential force, sin 10 times the weight, is left over; without friction the normal force alone
// leaves at best tan 10 (minimise sin(10) N + |1 - cos(10) N| over N: N = 1 / cos 10). Residuals
// scale with the weight. The leaning pair needs a residual at mu = 0.5 and none from mu = 1.
TEST(GroupStatics, ThePileImbalanceIsTheLeastResidualThatHoldsIt) {
  const double tol = 1e-9;
  EXPECT_NEAR(pile_imbalance({{0, -1, kUp}}, {1.0}, kUp, 0.5, 0.0)[0], 0.0, tol);
  EXPECT_NEAR(pile_imbalance({}, {2.0}, kUp, 0.5, 0.0)[0], 2.0, tol);
  const double ten = 10.0 * kPi / 180.0;
  const std::vector<StaticContact> incline{{0, -1, at_degrees(80.0)}};
  EXPECT_NEAR(pile_imbalance(incline, {1.0}, kUp, 0.5, 0.0)[0], std::sin(ten), tol);
  EXPECT_NEAR(pile_imbalance(incline, {3.0}, kUp, 0.5, 0.0)[0], 3.0 * std::sin(ten), tol);
  EXPECT_NEAR(pile_imbalance(incline, {1.0}, kUp, 0.0, 0.0)[0], std::tan(ten), tol);
  // A disk on the floor beside it is not charged for its neighbour.
  const std::vector<StaticContact> two{{0, -1, at_degrees(80.0)}, {1, -1, kUp}};
  const auto r2 = pile_imbalance(two, {1.0, 1.0}, kUp, 0.5, 0.0);
  EXPECT_NEAR(r2[0], std::sin(ten), tol);
  EXPECT_NEAR(r2[1], 0.0, tol);
  const std::vector<StaticContact> pair{
      {0, -1, kUp}, {1, 0, at_degrees(60.0)}, {1, -1, Vec2(-1.0, 0.0)}};
  const auto at_half = pile_imbalance(pair, {1.0, 1.0}, kUp, 0.5, 0.0);
  EXPECT_GT(at_half[0] + at_half[1], 1e-3);
  for (double r : pile_imbalance(pair, {1.0, 1.0}, kUp, 1.01, 0.0)) EXPECT_NEAR(r, 0.0, tol);
  EXPECT_TRUE(pile_imbalance({}, {}, kUp, 0.5, 0.0).empty());
  EXPECT_THROW(pile_imbalance({{0, 2, kUp}}, {1.0, 1.0}, kUp, 0.5, 0.0), std::invalid_argument);
}

TEST(GroupStatics, BadInputIsRefused) {
  EXPECT_THROW(group_in_balance({{0, 2, kUp}}, {1.0, 1.0}, kUp, 0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(group_in_balance({{0, 0, kUp}}, {1.0}, kUp, 0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(group_in_balance({{0, -1, kUp}}, {-1.0}, kUp, 0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(group_in_balance({{0, -1, Vec2(NAN, 1.0)}}, {1.0}, kUp, 0.5, 0.0),
               std::invalid_argument);
  EXPECT_THROW(group_in_balance({{0, -1, kUp}}, {1.0}, kUp, -0.5, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace clogsim
