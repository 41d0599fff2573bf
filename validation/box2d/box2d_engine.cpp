#include "validation/box2d/box2d_engine.hpp"

#include <box2d/box2d.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace clogsim {

void Box2DSettings::describe(SettingsRegistry& r) {
  using R = SettingsRegistry::Range;
  // Box2D steps in single precision: below a microsecond a step moves a disk at 1 m/s by less
  // than the float spacing of metre-sized coordinates, and at 1e-300 s the step count overflowed
  // and the disks did not move at all.
  r.add("box2d.time_step", &time_step, "s", "time step", R{1e-6, 1.0});
  r.add("box2d.velocity_iterations", &velocity_iterations, "velocity iterations per step", 1, 1000);
  r.add("box2d.position_iterations", &position_iterations, "position iterations per step", 1, 1000);
  r.add("box2d.restitution_threshold", &restitution_threshold, "m/s",
        "impacts slower than this are perfectly inelastic", R{0.0, 1e6});
  r.add("box2d.allow_sleep", &allow_sleep, "let slow bodies sleep (0.5 s below 1 cm/s)");
  r.add("box2d.kick_wakes", &kick_wakes, "kicks wake sleeping bodies");
  r.add("box2d.continuous", &continuous, "continuous collision detection");
  r.add("box2d.warm_starting", &warm_starting, "warm starting of the contact solver");
  r.add("box2d.edge_radius", &edge_radius, "m",
        "skin radius of the wall edges (Box2D's own: b2_polygonRadius = 0.01)", R{0.0, 1.0});
}

namespace {
b2Vec2 to_b2(const Vec2& v) {
  return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y()));
}

// Box2D computes in single precision: a scene value that is a finite double but not a finite float
// (or, for a positive quantity, rounds to 0 as a float) would be run as something else (a mass of
// 1e-46 kg became Box2D's default 1 kg; a friction of 1e39, infinity and then NaN).
void check_float(double x, const std::string& what, bool positive) {
  const float f = static_cast<float>(x);
  if (std::isfinite(f) && (!positive || f > 0.0f)) return;
  std::ostringstream os;
  os << what << " = " << x << " is beyond the single precision of the Box2D engine (as a float it "
     << "would be " << f << ")";
  throw std::invalid_argument(os.str());
}
}  // namespace

Box2DEngine::Box2DEngine(const Scene& scene, const Box2DSettings& settings)
    : settings_(settings), exit_line_(scene.exit_line) {
  if (scene.periodic) throw std::invalid_argument("the Box2D engine has no periodic boxes");
  if (scene.disks.size() != scene.initial.size())
    throw std::invalid_argument("scene: disks and initial states differ in number");
  check_float(scene.gravity.x(), "gravity x", false);
  check_float(scene.gravity.y(), "gravity y", false);
  check_float(scene.material.friction, "material.friction", false);
  world_ = std::make_unique<b2World>(to_b2(scene.gravity));
  world_->SetAllowSleeping(settings_.allow_sleep);
  world_->SetWarmStarting(settings_.warm_starting);
  world_->SetContinuousPhysics(settings_.continuous);
  world_->SetSubStepping(false);

  auto material = [&](b2FixtureDef& fd) {
    fd.friction = static_cast<float>(scene.material.friction);
    fd.restitution = static_cast<float>(scene.material.restitution);
    fd.restitutionThreshold = static_cast<float>(settings_.restitution_threshold);
  };
  b2BodyDef gd;
  ground_ = world_->CreateBody(&gd);
  for (const Wall& w : scene.walls) {
    b2EdgeShape edge;
    edge.SetTwoSided(to_b2(w.segment.a), to_b2(w.segment.b));
    edge.m_radius = static_cast<float>(settings_.edge_radius);
    b2FixtureDef fd;
    fd.shape = &edge;
    material(fd);
    walls_.push_back(ground_->CreateFixture(&fd));
  }
  for (std::size_t i = 0; i < scene.disks.size(); ++i) {
    const DiskProperties& p = scene.disks[i];
    const DiskState& s = scene.initial[i];
    if (!(p.radius > 0.0) || !(p.mass > 0.0) || !(p.inertia > 0.0))
      throw std::invalid_argument("scene: disk " + std::to_string(i) +
                                  " needs a positive radius, mass and inertia");
    const std::string disk = "disk " + std::to_string(i) + " ";
    check_float(p.radius, disk + "radius", true);
    check_float(p.mass, disk + "mass", true);
    check_float(p.inertia, disk + "moment of inertia", true);
    // Box2D moves a body by at most b2_maxTranslation per step and turns it by at most
    // b2_maxRotation, and silently caps it there: a disk that starts faster is refused (one that
    // gets faster is counted, "capped" in counters()).
    const double dt = settings_.time_step;
    if (s.velocity.norm() * dt > b2_maxTranslation || std::abs(s.omega) * dt > b2_maxRotation) {
      std::ostringstream os;
      os << disk << "starts at " << s.velocity.norm() << " m/s and " << s.omega
         << " rad/s: Box2D moves a body by at most b2_maxTranslation = " << b2_maxTranslation
         << " m and turns it by at most b2_maxRotation = " << b2_maxRotation
         << " rad per step of box2d.time_step = " << dt
         << " s, and caps it there (a shorter step raises the limits)";
      throw std::invalid_argument(os.str());
    }
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position = to_b2(s.position);
    bd.angle = static_cast<float>(s.angle);
    bd.linearVelocity = to_b2(s.velocity);
    bd.angularVelocity = static_cast<float>(s.omega);
    bd.linearDamping = 0.0f;
    bd.angularDamping = 0.0f;
    b2Body* body = world_->CreateBody(&bd);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(p.radius);
    b2FixtureDef fd;
    fd.shape = &circle;
    fd.density = 1.0f;  // replaced by the exact mass data below
    material(fd);
    body->CreateFixture(&fd);
    b2MassData md;
    md.mass = static_cast<float>(p.mass);
    md.center = b2Vec2(0.0f, 0.0f);
    md.I = static_cast<float>(p.inertia);
    body->SetMassData(&md);
    disks_.push_back(body);
  }
  below_.assign(disks_.size(), false);
}

Box2DEngine::~Box2DEngine() = default;

std::vector<int> Box2DEngine::advance(double t_end) {
  // The state lives on the step grid n * time_step; time() reports t_end once the grid point
  // nearest to it is reached, so that the caller's schedule (kicks every 0.1 s) is kept exactly.
  if (!(t_end / settings_.time_step < 9e18)) {
    std::ostringstream os;
    os << "Box2DEngine::advance: t = " << t_end
       << " s is beyond the step counter's reach at box2d.time_step = " << settings_.time_step
       << " s";
    throw std::invalid_argument(os.str());
  }
  const long long target = std::llround(t_end / settings_.time_step);
  std::vector<int> exits;
  const float dt = static_cast<float>(settings_.time_step);
  // Box2D's own test, squared (b2_maxTranslationSquared), less a margin for its rounding.
  constexpr float kCappedTranslationSquared =
      0.9999f * b2_maxTranslation * 0.9999f * b2_maxTranslation;
  while (steps_ < target) {
    world_->Step(dt, settings_.velocity_iterations, settings_.position_iterations);
    ++steps_;
    for (const b2Body* b : disks_)  // moved at Box2D's caps (see the constructor)
      if (b->GetLinearVelocity().LengthSquared() * dt * dt >= kCappedTranslationSquared ||
          std::abs(b->GetAngularVelocity()) * dt >= 0.9999f * b2_maxRotation)
        ++capped_;
    time_ = static_cast<double>(steps_) * settings_.time_step;
    if (exit_line_) {
      for (std::size_t i = 0; i < disks_.size(); ++i) {
        if (!below_[i] && disks_[i]->GetPosition().y < *exit_line_) {
          below_[i] = true;
          exits.push_back(static_cast<int>(i));
        }
      }
      if (!exits.empty()) return exits;
    }
  }
  time_ = std::max(time_, t_end);
  return exits;
}

void Box2DEngine::apply_impulses(const std::vector<Vec2>& impulses) {
  if (impulses.size() != disks_.size())
    throw std::invalid_argument("apply_impulses: one impulse per disk expected");
  for (std::size_t i = 0; i < disks_.size(); ++i)
    disks_[i]->ApplyLinearImpulseToCenter(to_b2(impulses[i]), settings_.kick_wakes);
}

void Box2DEngine::place_disk(int id, const Vec2& position) {
  b2Body* b = disks_.at(id);
  b->SetTransform(to_b2(position), b->GetAngle());
  b->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  b->SetAngularVelocity(0.0f);
  b->SetAwake(true);
  below_[id] = false;
}

DiskState Box2DEngine::state(int id) const {
  const b2Body* b = disks_.at(id);
  DiskState s;
  s.position = Vec2(b->GetPosition().x, b->GetPosition().y);
  s.velocity = Vec2(b->GetLinearVelocity().x, b->GetLinearVelocity().y);
  s.angle = b->GetAngle();
  s.omega = b->GetAngularVelocity();
  return s;
}

void Box2DEngine::remove_wall(int index) {
  b2Fixture* f = walls_.at(index);
  if (!f) throw std::logic_error("remove_wall: wall already removed");
  ground_->DestroyFixture(f);
  walls_[index] = nullptr;
  for (b2Body* b : disks_) b->SetAwake(true);
}

nlohmann::json Box2DEngine::settings() const {
  return {
      {"time_step", settings_.time_step},
      {"velocity_iterations", settings_.velocity_iterations},
      {"position_iterations", settings_.position_iterations},
      {"restitution_threshold", settings_.restitution_threshold},
      {"allow_sleep", settings_.allow_sleep},
      {"kick_wakes", settings_.kick_wakes},
      {"continuous", settings_.continuous},
      {"warm_starting", settings_.warm_starting},
      {"edge_radius", settings_.edge_radius},
      {"box2d_package_version", CLOGSIM_BOX2D_PACKAGE_VERSION},
      {"box2d_version", std::to_string(b2_version.major) + "." + std::to_string(b2_version.minor) +
                            "." + std::to_string(b2_version.revision)},
      {"compiled_constants",
       {{"b2_linearSlop", b2_linearSlop},
        {"b2_polygonRadius", b2_polygonRadius},
        {"b2_timeToSleep", b2_timeToSleep},
        {"b2_linearSleepTolerance", b2_linearSleepTolerance},
        {"b2_angularSleepTolerance", b2_angularSleepTolerance},
        {"b2_maxLinearCorrection", b2_maxLinearCorrection},
        {"b2_baumgarte", b2_baumgarte},
        {"b2_maxTranslation", b2_maxTranslation},
        {"b2_maxRotation", b2_maxRotation}}},
      {"mixing", "friction sqrt(f1 f2), restitution max(e1, e2)"}};
}

nlohmann::json Box2DEngine::counters() const {
  return {{"steps", steps_}, {"capped", capped_}};
}

}  // namespace clogsim
