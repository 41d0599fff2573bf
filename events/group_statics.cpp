// The joint equilibrium of a sleep group as a linear feasibility problem (group_statics.hpp).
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

}  // namespace

bool group_in_balance(const std::vector<StaticContact>& contacts, const std::vector<double>& weight,
                      const Vec2& up, double mu, double tilt) {
  const int disks = static_cast<int>(weight.size());
  if (!(mu >= 0.0) || !std::isfinite(mu) || !(tilt >= 0.0) || !std::isfinite(tilt) ||
      !up.allFinite())
    throw std::invalid_argument(
        "group_in_balance: mu, tilt and up must be finite, mu and tilt not negative");
  for (double w : weight)
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("group_in_balance: a weight is negative or not finite");
  for (const StaticContact& c : contacts)
    if (c.a < 0 || c.a >= disks || c.b < -1 || c.b >= disks || c.b == c.a || !c.normal.allFinite())
      throw std::invalid_argument("group_in_balance: contact of disks " + std::to_string(c.a) +
                                  " and " + std::to_string(c.b) + " for a group of " +
                                  std::to_string(disks));
  if (disks == 0) return true;
  // Forces in units of the largest weight, so that the simplex's tolerances are relative.
  double scale = 0.0;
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
  if (n_contacts == 0) {
    // No unknowns: only weightless disks are in balance.
    for (double w : weight)
      if (w > 0.0) return false;
    return true;
  }
  glp_add_cols(lp.get(), 2 * n_contacts);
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
  glp_load_matrix(lp.get(), static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  const int ret = glp_simplex(lp.get(), &parm);
  return ret == 0 && glp_get_prim_stat(lp.get()) == GLP_FEAS;
}

}  // namespace clogsim
