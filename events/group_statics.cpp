// The joint equilibrium of a sleep group as a linear feasibility problem (group_statics.hpp), and
// the least residual forces of a pile that cannot stand (pile_imbalance: the same rows with slack).
// Unknowns: N_c >= 0 and T_c per contact. Rows: for each disk, the force balance (x, y) and the
// relaxed torque balance, sum T - tilt sum N <= 0 and sum T + tilt sum N >= 0; for each contact,
// the Coulomb cone m N_c - T_c >= 0 and m N_c + T_c >= 0, m = max(mu, tilt). Any feasible point
// will do: the objective is 0, and the simplex answers whether the rows can be met.
#include "events/group_statics.hpp"

#include <glpk.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace clogsim {

namespace {

struct LpDeleter {
  void operator()(glp_prob* p) const { glp_delete_prob(p); }
};

// The rows and columns of both problems. With `slack`, each disk k also has five columns after
// the contacts' (5 k + 2 n_contacts + 1 ...): the force residuals s_x+, s_x-, s_y+, s_y- (in its
// force rows with +1, -1) and the torque residual u (widening its two torque rows), all >= 0 and
// costing 1 each, so that the simplex minimises the total residual. Returns nullptr when the
// answer is known without a simplex (no disks; no contacts and no slack), with `trivial` set.
std::unique_ptr<glp_prob, LpDeleter> build(const std::vector<StaticContact>& contacts,
                                           const std::vector<double>& weight, const Vec2& up,
                                           double mu, double tilt, bool slack, double& scale,
                                           bool& trivial) {
  const int disks = static_cast<int>(weight.size());
  if (!(mu >= 0.0) || !std::isfinite(mu) || !(tilt >= 0.0) || !std::isfinite(tilt) ||
      !up.allFinite())
    throw std::invalid_argument(
        "group_statics: mu, tilt and up must be finite, mu and tilt not negative");
  for (double w : weight)
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("group_statics: a weight is negative or not finite");
  for (const StaticContact& c : contacts)
    if (c.a < 0 || c.a >= disks || c.b < -1 || c.b >= disks || c.b == c.a || !c.normal.allFinite())
      throw std::invalid_argument("group_statics: contact of disks " + std::to_string(c.a) +
                                  " and " + std::to_string(c.b) + " for a group of " +
                                  std::to_string(disks));
  trivial = true;
  if (disks == 0) return nullptr;
  // Forces in units of the largest weight, so that the simplex's tolerances are relative.
  scale = 0.0;
  for (double w : weight) scale = std::max(scale, w);
  if (scale == 0.0) scale = 1.0;

  std::unique_ptr<glp_prob, LpDeleter> lp(glp_create_prob());
  const int n_contacts = static_cast<int>(contacts.size());
  const double cone = std::max(mu, tilt);
  const bool friction = cone > 0.0;
  const int rows = 4 * disks + (friction ? 2 * n_contacts : 0);
  glp_add_rows(lp.get(), rows);
  for (int k = 0; k < disks; ++k) {
    const double w = weight[k] / scale;
    glp_set_row_bnds(lp.get(), 4 * k + 1, GLP_FX, w * up.x(), w * up.x());
    glp_set_row_bnds(lp.get(), 4 * k + 2, GLP_FX, w * up.y(), w * up.y());
    glp_set_row_bnds(lp.get(), 4 * k + 3, GLP_UP, 0.0, 0.0);  // sum T - tilt sum N <= 0
    glp_set_row_bnds(lp.get(), 4 * k + 4, GLP_LO, 0.0, 0.0);  // sum T + tilt sum N >= 0
  }
  if (n_contacts == 0 && !slack) {
    // No unknowns: only weightless disks are in balance.
    for (double w : weight)
      if (w > 0.0) trivial = false;
    return nullptr;
  }
  trivial = false;
  glp_add_cols(lp.get(), 2 * n_contacts + (slack ? 5 * disks : 0));
  // GLPK's sparse triplets are 1-based: entry 0 is unused.
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  auto put = [&](int row, int col, double value) {
    ia.push_back(row);
    ja.push_back(col);
    ar.push_back(value);
  };
  for (int c = 0; c < n_contacts; ++c) {
    const StaticContact& k = contacts[c];
    const int n_col = 2 * c + 1, t_col = 2 * c + 2;
    glp_set_col_bnds(lp.get(), n_col, GLP_LO, 0.0, 0.0);
    if (friction)
      glp_set_col_bnds(lp.get(), t_col, GLP_FR, 0.0, 0.0);
    else
      glp_set_col_bnds(lp.get(), t_col, GLP_FX, 0.0, 0.0);
    const Vec2 n = k.normal, t = perp(k.normal);
    for (int side = 0; side < 2; ++side) {
      const int disk = side == 0 ? k.a : k.b;
      if (disk < 0) continue;
      const double sign = side == 0 ? 1.0 : -1.0;  // b feels the opposite force
      put(4 * disk + 1, n_col, sign * n.x());
      put(4 * disk + 1, t_col, sign * t.x());
      put(4 * disk + 2, n_col, sign * n.y());
      put(4 * disk + 2, t_col, sign * t.y());
      put(4 * disk + 3, t_col, 1.0);  // the same turn for both disks
      put(4 * disk + 3, n_col, -tilt);
      put(4 * disk + 4, t_col, 1.0);
      put(4 * disk + 4, n_col, tilt);
    }
    if (friction) {
      const int row = 4 * disks + 2 * c + 1;
      glp_set_row_bnds(lp.get(), row, GLP_LO, 0.0, 0.0);  // m N - T >= 0
      put(row, n_col, cone);
      put(row, t_col, -1.0);
      glp_set_row_bnds(lp.get(), row + 1, GLP_LO, 0.0, 0.0);  // m N + T >= 0
      put(row + 1, n_col, cone);
      put(row + 1, t_col, 1.0);
    }
  }
  if (slack) {
    glp_set_obj_dir(lp.get(), GLP_MIN);
    for (int k = 0; k < disks; ++k) {
      const int first = 2 * n_contacts + 5 * k + 1;
      for (int c = 0; c < 5; ++c) {
        glp_set_col_bnds(lp.get(), first + c, GLP_LO, 0.0, 0.0);
        glp_set_obj_coef(lp.get(), first + c, 1.0);
      }
      put(4 * k + 1, first, 1.0);
      put(4 * k + 1, first + 1, -1.0);
      put(4 * k + 2, first + 2, 1.0);
      put(4 * k + 2, first + 3, -1.0);
      put(4 * k + 3, first + 4, -1.0);  // sum T - tilt sum N - u <= 0
      put(4 * k + 4, first + 4, 1.0);   // sum T + tilt sum N + u >= 0
    }
  }
  glp_load_matrix(lp.get(), static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  return lp;
}

// GLPK's primal simplex, quiet, without presolve; true if it ended with a feasible point.
bool solve(glp_prob* lp) {
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  const int ret = glp_simplex(lp, &parm);
  return ret == 0 && glp_get_prim_stat(lp) == GLP_FEAS;
}

}  // namespace

bool group_in_balance(const std::vector<StaticContact>& contacts, const std::vector<double>& weight,
                      const Vec2& up, double mu, double tilt) {
  double scale = 1.0;
  bool trivial = false;
  const auto lp = build(contacts, weight, up, mu, tilt, false, scale, trivial);
  return lp ? solve(lp.get()) : trivial;
}

std::vector<double> pile_imbalance(const std::vector<StaticContact>& contacts,
                                   const std::vector<double>& weight, const Vec2& up, double mu,
                                   double tilt) {
  double scale = 1.0;
  bool trivial = false;
  const auto lp = build(contacts, weight, up, mu, tilt, true, scale, trivial);
  std::vector<double> residual(weight.size(), 0.0);
  if (!lp) return residual;  // no disks
  // Always feasible (the residuals can take the whole weight); a failure of the simplex itself
  // (never seen) answers the whole weight of every disk, so that nothing passes unseen.
  const bool solved = solve(lp.get()) && glp_get_status(lp.get()) == GLP_OPT;
  const int first = 2 * static_cast<int>(contacts.size()) + 1;
  for (std::size_t k = 0; k < weight.size(); ++k) {
    if (!solved) {
      residual[k] = weight[k];
      continue;
    }
    double sum = 0.0;
    for (int c = 0; c < 5; ++c)
      sum += glp_get_col_prim(lp.get(), first + 5 * static_cast<int>(k) + c);
    residual[k] = sum * scale;
  }
  return residual;
}

}  // namespace clogsim
