#include "protocol/preparation.hpp"

#include <chrono>
#include <cmath>
#include <random>

#include "contact/hertz_mindlin.hpp"
#include "dem/dem_solver.hpp"
#include "model/errors.hpp"
#include "protocol/random_vector.hpp"

namespace granpack {

Protocol protocol_from_string(const std::string& s) {
  if (s == "A" || s == "a") return Protocol::A;
  if (s == "B" || s == "b") return Protocol::B;
  if (s == "C" || s == "c") return Protocol::C;
  if (s == "D" || s == "d") return Protocol::D;
  throw InputError("protocol = '" + s + "': must be one of A, B, C, D");
}

std::string to_string(Protocol p) {
  switch (p) {
    case Protocol::A: return "A";
    case Protocol::B: return "B";
    case Protocol::C: return "C";
    case Protocol::D: return "D";
  }
  return "?";
}

void VibrationOptions::validate() const {
  check_fields(*this, "VibrationOptions");
}

void PreparationOptions::validate() const {
  check_fields(*this, "PreparationOptions");
}

void dilate_and_agitate(Packing& p, double dilation, double agitation, double pressure,
                        std::uint64_t seed) {
  const double g = 1.0 + dilation;
  p.position_fine.clear();  // positions and cell are rescaled as plain doubles
  p.cell.length_fine.setZero();
  p.cell.length *= g;
  p.cell.strain_rate.setZero();
  for (auto& x : p.position) x *= g;
  p.contacts.clear();  // every contact opens: deflections ~ a/kappa << dilation a
  const int n = p.size();
  // rms speed v = agitation sqrt(a^3 P / m) (= a / sqrt(m/(aP)), the pressure's velocity
  // scale ~ sqrt(P / rho)): each Cartesian component has variance v^2/3.
  const double a = p.mean_diameter();
  const double v = agitation * std::sqrt(a * a * a * pressure / p.mean_mass());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, v / std::sqrt(3.0));
  Vec3 momentum = Vec3::Zero();
  double mass = 0.0;
  for (int k = 0; k < n; ++k) {
    p.velocity[k] = random_vec3(normal, rng);
    p.angular_velocity[k].setZero();
    momentum += p.mass(k) * p.velocity[k];
    mass += p.mass(k);
  }
  for (int k = 0; k < n; ++k) p.velocity[k] -= momentum / mass;  // no drift of the whole
}

namespace {

void accumulate(DemSummary& total, const DemSummary& s) {
  const long steps = total.steps + s.steps, rebuilds = total.rebuilds + s.rebuilds;
  const long quenched = total.quenched + s.quenched;
  const double wall = total.wall_seconds + s.wall_seconds;
  const double time = total.simulated_time + s.simulated_time;
  total = s;
  total.steps = steps;
  total.rebuilds = rebuilds;
  total.quenched = quenched;
  total.wall_seconds = wall;
  total.simulated_time = time;
}

// The relaxation options of a preparation stage: pressure, bound on I, and the
// checkpoint of options.checkpoint (stage, and the cost before this relaxation began).
DemOptions stage_options(const PreparationOptions& o, const PreparationStage& stage,
                         const DemSummary& before) {
  DemOptions dem = o.dem;
  dem.pressure = o.pressure;
  dem.inertia_max = o.inertia_max;
  dem.cell_control = CellControl::Stress;
  dem.checkpoint = nullptr;
  if (o.checkpoint) {
    const auto t0 = std::chrono::steady_clock::now();
    dem.checkpoint = [&o, stage, steps = before.steps, wall = before.wall_seconds, t0](
                         const Packing& p, long step) {
      PreparationResume r{p, stage, steps + step,
                          wall + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
      if (stage.phase == PreparationStage::Phase::Agitation) r.stage.agitation_steps += step;
      o.checkpoint(r);
    };
  }
  return dem;
}

}  // namespace

PreparationResult prepare(const PreparationOptions& o, const PreparationResume* from) {
  o.validate();
  GasOptions gas = o.gas;
  switch (o.protocol) {
    case Protocol::A:
    case Protocol::C: gas.material.friction = 0.0; break;  // C taps an A state
    case Protocol::B: gas.material.friction = o.friction_b; break;
    case Protocol::D: break;  // the material's mu (0.3)
  }
  PreparationResult r;
  r.stages = 0;
  using Phase = PreparationStage::Phase;
  if (from) {
    const PreparationStage& st = from->stage;
    const int taps = o.protocol == Protocol::C ? o.vibration.taps : 0;
    if (st.tap < 0 || st.tap > taps || (st.tap == 0 && st.phase == Phase::Agitation) ||
        st.agitation_steps < 0 || from->steps < 0)
      throw InputError("cannot resume protocol " + to_string(o.protocol) + " at tap " +
                       std::to_string(st.tap) + " (" + to_string(st.phase) +
                       "): no such stage" + (taps ? "" : " (only protocol C has taps)"));
    if (from->packing.size() != gas.n)
      throw InputError("cannot resume a preparation of n = " + std::to_string(gas.n) +
                       " from a state of " + std::to_string(from->packing.size()) + " grains");
    r.packing = from->packing;
    r.stage = st;
    r.summary.steps = from->steps;
    r.summary.wall_seconds = from->wall_seconds;
  } else {
    r.packing = make_granular_gas(gas);
    if (o.gas_agitation > 0.0)  // an agitated gas: velocities only (no dilation)
      dilate_and_agitate(r.packing, 0.0, o.gas_agitation, o.pressure,
                         gas.seed * 0x2545F4914F6CDD1DULL + 7);
  }
  if (r.stage.tap == 0) {
    r.stage.phase = Phase::Recompression;
    accumulate(r.summary, DemSolver(stage_options(o, r.stage, r.summary)).run(r.packing));
    ++r.stages;
    if (o.protocol != Protocol::C || !r.summary.equilibrium()) return r;
    r.stage = PreparationStage{1, Phase::Start, 0};
  }
  r.stages += vibrate(r.packing, o, r.summary, &r.stage);
  return r;
}

int vibrate(Packing& p, const PreparationOptions& o, DemSummary& summary,
            PreparationStage* at) {
  using Phase = PreparationStage::Phase;
  o.validate();
  PreparationStage first{1, Phase::Start, 0};
  PreparationStage& stage = at ? *at : first;
  const VibrationOptions& v = o.vibration;
  if (stage.tap < 1 || stage.tap > v.taps)
    throw InputError("vibrate: tap " + std::to_string(stage.tap) + " is not in 1.." +
                     std::to_string(v.taps));
  int stages = 0;
  const double a = p.mean_diameter(), m = p.mean_mass();
  const double time_unit = std::sqrt(m / (a * o.pressure));  // sqrt(m/(aP)), s
  // Step count of the free agitation: DEM's time step with no contact stiffer than the
  // stiffness floor K_N(h = a/kappa) (dem/dem_options.hpp); collisions are soft at these
  // speeds, so the simulated time is agitation_time to within the time step's changes.
  const double kappa = reduced_stiffness(p.material, o.pressure);
  double m_min = INFINITY;
  for (int k = 0; k < p.size(); ++k) m_min = std::min(m_min, p.mass(k));
  const double dt = o.dem.time_step_fraction *
                    std::sqrt(m_min / hertz_normal_stiffness(p.material.effective_modulus(),
                                                             a / 4.0, a / kappa));
  const long agitation_steps = static_cast<long>(std::ceil(v.agitation_time * time_unit / dt));
  for (;;) {
    p.material.friction = v.friction;
    if (stage.phase == Phase::Start) {
      // A tap boundary: the equilibrium this tap shakes, so that a kill during a short tap
      // (no timed checkpoint yet) loses at most this tap.
      if (o.checkpoint) o.checkpoint(PreparationResume{p, stage, summary.steps, summary.wall_seconds});
      dilate_and_agitate(p, v.dilation, v.agitation, o.pressure,
                         o.gas.seed * 0x9E3779B97F4A7C15ULL + 1000003ULL * stage.tap);
      stage.phase = agitation_steps > 0 ? Phase::Agitation : Phase::Recompression;
      stage.agitation_steps = 0;
    }
    if (stage.phase == Phase::Agitation) {
      DemOptions free = stage_options(o, stage, summary);
      free.cell_control = CellControl::Fixed;
      free.max_steps = std::max(0L, agitation_steps - stage.agitation_steps);
      if (v.agitation_friction >= 0.0) p.material.friction = v.agitation_friction;
      const DemSummary s = DemSolver(free).run(p);
      p.material.friction = v.friction;
      stage.agitation_steps += s.steps;
      accumulate(summary, s);
      if (summary.termination == Termination::Interrupted ||
          summary.termination == Termination::NumericalFailure)
        return stages;
      stage.phase = Phase::Recompression;
    }
    accumulate(summary, DemSolver(stage_options(o, stage, summary)).run(p));
    ++stages;
    if (!summary.equilibrium() || stage.tap == v.taps) return stages;
    stage = PreparationStage{stage.tap + 1, Phase::Start, 0};
  }
}

std::string to_string(PreparationStage::Phase phase) {
  switch (phase) {
    case PreparationStage::Phase::Start: return "start";
    case PreparationStage::Phase::Agitation: return "agitation";
    case PreparationStage::Phase::Recompression: return "recompression";
  }
  return "?";
}

PreparationStage::Phase phase_from_string(const std::string& s) {
  if (s == "start") return PreparationStage::Phase::Start;
  if (s == "agitation") return PreparationStage::Phase::Agitation;
  if (s == "recompression") return PreparationStage::Phase::Recompression;
  throw InputError("preparation phase = '" + s +
                   "': must be one of start, agitation, recompression");
}

}  // namespace granpack
