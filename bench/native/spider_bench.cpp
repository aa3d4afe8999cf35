// The arachnoid scene in native Bullet 3.24 (Debian's libbullet-dev): the
// reference for `arachne bench`. It reads the model that src/cli/bench.ts
// writes from src/sim/arachnoid-data.ts + model.ts (mass preset, shapes,
// frames, groups/masks, hinge limits, rest angles) and builds the world the
// way SpiderWorld.buildEpisode does: ground first, then bodies and hinges in
// the model's order, the same solver settings, setLimit only where the limit
// is effective, DISABLE_DEACTIVATION on every part.
//
// A control tick is what SpiderWorld.step does: motor law from the last state
// (preparation: clamp(rest - angle, prepClamp) x prepGain at prepImpulse;
// control: held joints clamp(rest - angle, heldClamp) x heldGain, actuated
// joints gain x (target - angle), impulse maxMotorImpulse), apply all motors,
// `substeps` x stepSimulation(dt, 0, dt), read state (poses, velocities, hinge
// angles, ground contacts). It uses the very same ArachneIO helper the wasm
// build binds (wasm/arachne_io.h), so both sides do identical per-tick work.
//
//   spider_bench MODEL.json TICKS REPS
// prints one JSON line: best and median control ticks/s (wall clock; also
// per CPU-second in cpu_rates, steadier on a shared machine) over REPS fresh
// episodes (each: build, 61 preparation ticks, then TICKS timed control ticks
// holding the rest pose), the final sternum height, fell, and the state hash.
#include <btBulletDynamicsCommon.h>
#include <cstdint>
#include <vector>
// The int buffer getters are wasm heap offsets; native code uses the *Data() pointers.
#include "../../wasm/arachne_io.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

// ---- a minimal JSON reader (objects, arrays, numbers, strings, booleans) ----
struct Json {
  enum Kind { Null, Bool, Number, String, Array, Object } kind = Null;
  double num = 0;
  bool flag = false;
  std::string str;
  std::vector<Json> items;
  std::map<std::string, Json> fields;

  const Json& operator[](const std::string& k) const {
    auto it = fields.find(k);
    if (kind != Object || it == fields.end()) throw std::runtime_error("model json: missing field " + k);
    return it->second;
  }
  const Json& operator[](size_t i) const {
    if (kind != Array || i >= items.size()) throw std::runtime_error("model json: index out of range");
    return items[i];
  }
  bool has(const std::string& k) const { return kind == Object && fields.count(k) > 0; }
  double n() const {
    if (kind != Number) throw std::runtime_error("model json: expected a number");
    return num;
  }
  size_t size() const { return items.size(); }
};

class JsonParser {
public:
  explicit JsonParser(const std::string& s) : s_(s) {}
  Json parse() {
    Json v = value();
    ws();
    if (i_ != s_.size()) fail("trailing characters");
    return v;
  }

private:
  [[noreturn]] void fail(const char* what) {
    throw std::runtime_error(std::string("model json: ") + what + " at offset " + std::to_string(i_));
  }
  void ws() { while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t')) ++i_; }
  bool eat(char c) { ws(); if (i_ < s_.size() && s_[i_] == c) { ++i_; return true; } return false; }
  void expect(char c) { if (!eat(c)) fail("unexpected character"); }
  std::string string() {
    expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') { ++i_; if (i_ >= s_.size()) fail("bad escape"); }
      out += s_[i_++];
    }
    expect('"');
    return out;
  }
  Json value() {
    ws();
    if (i_ >= s_.size()) fail("unexpected end");
    Json v;
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      v.kind = Json::Object;
      if (eat('}')) return v;
      do { ws(); std::string k = string(); expect(':'); v.fields[k] = value(); } while (eat(','));
      expect('}');
    } else if (c == '[') {
      ++i_;
      v.kind = Json::Array;
      if (eat(']')) return v;
      do v.items.push_back(value()); while (eat(','));
      expect(']');
    } else if (c == '"') {
      v.kind = Json::String;
      v.str = string();
    } else if (s_.compare(i_, 4, "true") == 0) { v.kind = Json::Bool; v.flag = true; i_ += 4; }
    else if (s_.compare(i_, 5, "false") == 0) { v.kind = Json::Bool; i_ += 5; }
    else if (s_.compare(i_, 4, "null") == 0) { i_ += 4; }
    else {
      char* end = nullptr;
      v.kind = Json::Number;
      v.num = std::strtod(s_.c_str() + i_, &end);
      if (end == s_.c_str() + i_) fail("bad number");
      i_ = (size_t)(end - s_.c_str());
    }
    return v;
  }
  const std::string& s_;
  size_t i_ = 0;
};

// ---- the scene ----
static const int DISABLE_DEACTIVATION_STATE = 4;
static const int STATIC_FILTER = 2;

static btTransform makeTransform(const Json& frame) {
  btTransform t;
  t.setIdentity();
  const Json& o = frame["origin"];
  t.setOrigin(btVector3((btScalar)o[0].n(), (btScalar)o[1].n(), (btScalar)o[2].n()));
  const Json& r = frame["basisRows"];
  t.getBasis().setValue((btScalar)r[0][0].n(), (btScalar)r[0][1].n(), (btScalar)r[0][2].n(),
                        (btScalar)r[1][0].n(), (btScalar)r[1][1].n(), (btScalar)r[1][2].n(),
                        (btScalar)r[2][0].n(), (btScalar)r[2][1].n(), (btScalar)r[2][2].n());
  return t;
}

static btCollisionShape* makeShape(const Json& s) {
  const std::string& type = s["type"].str;
  if (type == "box") {
    const Json& h = s["halfExtents"];
    auto* b = new btBoxShape(btVector3((btScalar)h[0].n(), (btScalar)h[1].n(), (btScalar)h[2].n()));
    b->setMargin((btScalar)s["margin"].n());
    return b;
  }
  if (type == "sphere") return new btSphereShape((btScalar)s["radius"].n());
  if (type == "coneZ") {
    auto* c = new btConeShapeZ((btScalar)s["radius"].n(), (btScalar)s["height"].n());
    c->setMargin((btScalar)s["margin"].n());
    return c;
  }
  throw std::runtime_error("model json: unknown shape " + type);
}

struct Params {
  double gravity, erp, cfm, friction, prepGain, prepClamp, prepImpulse, heldGain, heldClamp, motorGain,
      maxMotorImpulse, maxMotorVelocity;
  int iterations, substeps, controlHz, prepTicks;
};

static double clampAbs(double v, double limit) { return v < -limit ? -limit : v > limit ? limit : v; }

class Scene {
public:
  Scene(const Json& model, const std::vector<btCollisionShape*>& shapes, btCollisionShape* groundShape, const Params& p)
      : m_(model), p_(p) {
    config_.reset(new btDefaultCollisionConfiguration());
    dispatcher_.reset(new btCollisionDispatcher(config_.get()));
    broadphase_.reset(new btDbvtBroadphase());
    solver_.reset(new btSequentialImpulseConstraintSolver());
    world_.reset(new btDiscreteDynamicsWorld(dispatcher_.get(), broadphase_.get(), solver_.get(), config_.get()));
    world_->setGravity(btVector3(0, (btScalar)p.gravity, 0));
    btContactSolverInfo& info = world_->getSolverInfo();
    info.m_numIterations = p.iterations;
    info.m_erp = (btScalar)p.erp;
    info.m_globalCfm = (btScalar)p.cfm;
    info.m_minimumSolverBatchSize = 128;

    btTransform gt;
    gt.setIdentity();
    gt.setOrigin(btVector3(0, -1, 0));
    ground_ = makeBody(0, groundShape, gt);
    world_->addRigidBody(ground_, STATIC_FILTER, -1 ^ STATIC_FILTER);

    const Json& bodies = m_["bodies"];
    for (size_t i = 0; i < bodies.size(); ++i) {
      const Json& b = bodies[i];
      btRigidBody* body = makeBody(b["mass"].n(), shapes[i], makeTransform(b));
      body->setActivationState(DISABLE_DEACTIVATION_STATE);
      world_->addRigidBody(body, (int)b["group"].n(), (int)b["mask"].n());
      bodies_.push_back(body);
    }
    const Json& hinges = m_["hinges"];
    for (size_t i = 0; i < hinges.size(); ++i) {
      const Json& h = hinges[i];
      btTransform ta = makeTransform(h["frameA"]);
      btTransform tb = makeTransform(h["frameB"]);
      auto* hinge = new btHingeConstraint(*bodies_[(size_t)h["a"].n()], *bodies_[(size_t)h["b"].n()], ta, tb, false);
      if (h["limitEffective"].flag)
        hinge->setLimit((btScalar)h["lowerRad"].n(), (btScalar)h["upperRad"].n(), (btScalar)h["softness"].n(),
                        (btScalar)h["biasFactor"].n(), (btScalar)h["relaxation"].n());
      world_->addConstraint(hinge, false);
      hinges_.push_back(hinge);
    }
    io_.reset(new ArachneIO(world_.get(), (int)bodies_.size(), (int)hinges_.size()));
    for (auto* b : bodies_) io_->addBody(b);
    for (auto* h : hinges_) io_->addHinge(h);
    io_->setGround(ground_);
    io_->readState();

    for (const Json& v : m_["restRad"].items) rest_.push_back(v.n());
    for (const Json& v : m_["actuated"].items) actuated_.push_back((int)v.n());
    for (const Json& v : m_["held"].items) held_.push_back((int)v.n());
    for (const Json& v : m_["jointMid"].items) mid_.push_back(v.n());
    for (const Json& v : m_["jointHalf"].items) half_.push_back(v.n());
    for (const Json& v : m_["vital"].items) vital_.push_back((int)v.n());
    sternum_ = (int)m_["sternum"].n();
  }

  ~Scene() {
    io_.reset();
    for (int i = (int)hinges_.size() - 1; i >= 0; --i) { world_->removeConstraint(hinges_[i]); delete hinges_[i]; }
    for (int i = (int)bodies_.size() - 1; i >= 0; --i) { world_->removeRigidBody(bodies_[i]); freeBody(bodies_[i]); }
    world_->removeRigidBody(ground_);
    freeBody(ground_);
  }

  bool inControl() const { return prepTicks_ >= p_.prepTicks; }

  // One control tick, as SpiderWorld.step.
  void step(const std::vector<double>& actions) {
    const float* angle = io_->anglesData();
    float* motor = io_->motorsData();
    if (!inControl()) {
      for (size_t h = 0; h < hinges_.size(); ++h) {
        motor[2 * h] = (float)(clampAbs(rest_[h] - angle[h], p_.prepClamp) * p_.prepGain);
        motor[2 * h + 1] = (float)p_.prepImpulse;
      }
    } else {
      for (int h : held_) {
        motor[2 * h] = (float)(clampAbs(rest_[h] - angle[h], p_.heldClamp) * p_.heldGain);
        motor[2 * h + 1] = (float)p_.maxMotorImpulse;
      }
      for (size_t j = 0; j < actuated_.size(); ++j) {
        const int h = actuated_[j];
        const double target = mid_[j] + std::max(-1.0, std::min(1.0, actions[j])) * half_[j];
        double v = p_.motorGain * (target - angle[h]);
        if (p_.maxMotorVelocity > 0) v = clampAbs(v, p_.maxMotorVelocity);
        motor[2 * h] = (float)v;
        motor[2 * h + 1] = (float)p_.maxMotorImpulse;
      }
    }
    io_->applyMotors();
    io_->step(p_.substeps, (float)(1.0 / (p_.controlHz * p_.substeps)));
    io_->readState();
    if (inControl()) ++controlTicks_;
    else ++prepTicks_;
    if (inControl() && !fell_) {
      const int32_t* contacts = io_->contactsData();
      for (int b : vital_) if (contacts[b]) { fell_ = true; break; }
    }
  }

  double sternumHeight() const { return io_->posesData()[7 * sternum_ + 1]; }
  bool fell() const { return fell_; }
  std::string hash() {
    io_->computeHash();
    char buf[32];
    std::snprintf(buf, sizeof buf, "%08x%08x", (unsigned)io_->hashHi(), (unsigned)io_->hashLo());
    return buf;
  }

private:
  btRigidBody* makeBody(double mass, btCollisionShape* shape, const btTransform& t) {
    auto* motion = new btDefaultMotionState(t);
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia((btScalar)mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo ci((btScalar)mass, motion, shape, inertia);
    ci.m_friction = (btScalar)p_.friction;
    ci.m_restitution = 0;
    ci.m_linearDamping = 0;
    ci.m_angularDamping = 0;
    return new btRigidBody(ci);
  }
  static void freeBody(btRigidBody* b) { delete b->getMotionState(); delete b; }

  const Json& m_;
  Params p_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  btRigidBody* ground_ = nullptr;
  std::vector<btRigidBody*> bodies_;
  std::vector<btHingeConstraint*> hinges_;
  std::unique_ptr<ArachneIO> io_;
  std::vector<double> rest_, mid_, half_;
  std::vector<int> actuated_, held_, vital_;
  int sternum_ = 0;
  int prepTicks_ = 0, controlTicks_ = 0;
  bool fell_ = false;
};

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: spider_bench MODEL.json TICKS [REPS]\n");
    return 2;
  }
  try {
    std::ifstream in(argv[1]);
    if (!in) throw std::runtime_error(std::string("cannot read ") + argv[1]);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    const Json model = JsonParser(text).parse();
    const long ticks = std::atol(argv[2]);
    const int reps = argc > 3 ? std::atoi(argv[3]) : 1;
    if (ticks <= 0 || reps <= 0) throw std::runtime_error("TICKS and REPS must be positive");

    const Json& pj = model["params"];
    Params p;
    p.gravity = pj["gravity"].n();
    p.erp = pj["jointErp"].n();
    p.cfm = pj["globalCfm"].n();
    p.friction = pj["friction"].n();
    p.prepGain = pj["prepGain"].n();
    p.prepClamp = pj["prepClamp"].n();
    p.prepImpulse = pj["prepImpulse"].n();
    p.heldGain = pj["heldGain"].n();
    p.heldClamp = pj["heldClamp"].n();
    p.motorGain = pj["motorGain"].n();
    p.maxMotorImpulse = pj["maxMotorImpulse"].n();
    p.maxMotorVelocity = pj["maxMotorVelocity"].n();
    p.iterations = (int)pj["solverIterations"].n();
    p.substeps = (int)pj["substeps"].n();
    p.controlHz = (int)pj["controlHz"].n();
    p.prepTicks = (int)pj["prepTicks"].n();

    std::vector<btCollisionShape*> shapes;
    for (const Json& b : model["bodies"].items) shapes.push_back(makeShape(b["shape"]));
    btStaticPlaneShape groundShape(btVector3(0, 1, 0), 1);
    std::vector<double> actions;
    for (const Json& v : model["actions"].items) actions.push_back(v.n());

    std::vector<double> rates, cpuRates;
    double afterPrep = 0, height = 0;
    bool fell = false;
    std::string hash;
    for (int r = 0; r < reps; ++r) {
      Scene scene(model, shapes, &groundShape, p);
      while (!scene.inControl()) scene.step(actions);
      afterPrep = scene.sternumHeight();
      timespec c0, c1;
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
      const auto t0 = std::chrono::steady_clock::now();
      for (long t = 0; t < ticks; ++t) scene.step(actions);
      const auto t1 = std::chrono::steady_clock::now();
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
      rates.push_back((double)ticks / std::chrono::duration<double>(t1 - t0).count());
      cpuRates.push_back((double)ticks / ((double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec)));
      height = scene.sternumHeight();
      fell = scene.fell();
      hash = scene.hash();
    }
    for (auto* s : shapes) delete s;
    std::vector<double> sorted = rates;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];
    std::printf("{\"ticks\":%ld,\"reps\":%d,\"ticks_per_s\":%.1f,\"best_ticks_per_s\":%.1f,\"rates\":[", ticks, reps,
                median, sorted.back());
    for (size_t i = 0; i < rates.size(); ++i) std::printf("%s%.1f", i ? "," : "", rates[i]);
    std::printf("],\"cpu_rates\":[");
    for (size_t i = 0; i < cpuRates.size(); ++i) std::printf("%s%.1f", i ? "," : "", cpuRates[i]);
    std::printf("],\"sternum_after_prep\":%.4f,\"sternum_height\":%.4f,\"fell\":%s,\"hash\":\"%s\",\"bt_scalar_bytes\":%d}\n",
                afterPrep, height, fell ? "true" : "false", hash.c_str(), (int)sizeof(btScalar));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "spider_bench: %s\n", e.what());
    return 1;
  }
}
