#include "gnep/planner/gnep_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "gnep/planner/baseline_predictor.h"
#include "gnep/planner/miqp_io.h"

namespace gnep::planner {

const char* to_string(NeighbourSource source) {
  switch (source) {
    case NeighbourSource::kSharedIntention:
      return "intention";
    case NeighbourSource::kPrediction:
      return "prediction";
  }
  return "?";
}

GnepPlanner::GnepPlanner(GnepOptions options)
    : options_(std::move(options)),
      solver_(make_solver(options_.solver, options_.solver_options)),
      predictor_(std::make_shared<BaselinePredictor>()),
      board_(options_.channel),
      following_gaps_(options_.mpc, options_.safety) {
  ChanceConstraintParams intention;
  intention.alpha = options_.intention_margin.alpha;
  intention_margin_ = chance_constraint_gaps(intention, options_.intention_margin.model, options_.mpc);
  // A zero model (the default) leaves the rows as the paper's: no margin
  // at all, decided once here rather than per neighbour and step.
  if (std::all_of(intention_margin_.begin(), intention_margin_.end(), [](double m) { return m == 0.0; }))
    intention_margin_.clear();
  const ChanceConstraintParams& c = options_.chance_constraints;
  for (MotionClass motion : kMotionClasses) {
    const auto i = static_cast<std::size_t>(motion);
    chance_gaps_preceding_[i] = chance_constraint_gaps(c, c.preceding.of(motion), options_.mpc);
    chance_gaps_trailing_[i] = chance_constraint_gaps(c, c.trailing.of(motion), options_.mpc);
  }
}

void GnepPlanner::set_predictor(std::shared_ptr<const Predictor> predictor) {
  if (!predictor) throw std::invalid_argument("GnepPlanner::set_predictor: null predictor");
  predictor_ = std::move(predictor);
}

MpcProblem GnepPlanner::build_problem(const VehicleObservation& ego,
                                      std::vector<NeighbourTrajectory> neighbours) const {
  MpcProblem pb;
  pb.params = options_.mpc;
  pb.x0 = to_state(ego);
  const auto it = memory_.find(ego.id);
  const int last_lane = pb.params.num_lanes - 1;
  pb.previous_lane_command = it != memory_.end() ? it->second.lane_command
                                                 : std::clamp(static_cast<int>(std::lround(ego.l_lane)), 0, last_lane);
  pb.v_ref_mps = ego.speed_preference_mps;
  pb.s_ref_m = default_terminal_reference(pb.x0, pb.v_ref_mps, pb.params);
  pb.ego_length_m = ego.length_m;
  pb.ego_width_m = ego.width_m;
  pb.neighbours = std::move(neighbours);
  return pb;
}

EgoContext GnepPlanner::ego_context(const VehicleObservation& ego, double time_s) const {
  const MpcParams& p = options_.mpc;
  EgoContext c;
  c.observation = ego;
  const auto it = memory_.find(ego.id);
  if (it != memory_.end() && it->second.has_posted && time_s - it->second.posted.plan_time_s < p.horizon_steps * p.dt_s)
    c.trajectory = shift_intention_states(it->second.posted, p.model, time_s, p.dt_s, p.horizon_steps);
  else
    c.trajectory = constant_speed_states(ego, p);
  return c;
}

NeighbourTrajectory GnepPlanner::modelled_neighbour(const VehicleObservation& v, NeighbourRole role,
                                                    const EgoContext& context, MotionClass motion) const {
  NeighbourTrajectory nb = predictor_->predict(v, role, context, options_.mpc);
  // The chance constraints are the planner's to decide: (16a) keeps the gap
  // behind the immediate preceding vehicle, (16b) the gap ahead of the
  // immediate trailing one, each with the error model of the vehicle's
  // motion class.
  nb.extra_gap_behind_m.clear();
  nb.extra_gap_ahead_m.clear();
  if (options_.share_intentions && options_.asymmetric_margins) return nb;
  const auto i = static_cast<std::size_t>(motion);
  if (role == NeighbourRole::kImmediatePreceding) nb.extra_gap_behind_m = chance_gaps_preceding_[i];
  if (role == NeighbourRole::kImmediateTrailing) nb.extra_gap_ahead_m = chance_gaps_trailing_[i];
  return nb;
}

std::vector<NeighbourTrajectory> GnepPlanner::neighbours_of(
    const VehicleObservation& ego, const std::vector<VehicleObservation>& all, double time_s,
    const std::unordered_map<std::string, Intention>* final_plans, int* shared) const {
  const MpcParams& p = options_.mpc;
  const EgoContext& context = contexts_.at(ego.id);
  const double horizon_s = p.horizon_steps * p.dt_s;
  std::vector<NeighbourTrajectory> out;
  for (const SelectedNeighbour& n : index_->select(ego, options_.neighbours)) {
    const VehicleObservation& v = all[n.index];
    // Points into final_plans or at the board's copy (held by `delivered`).
    const Intention* intent = nullptr;
    std::shared_ptr<const Intention> delivered;
    if (v.is_cav && final_plans) {
      const auto it = final_plans->find(v.id);
      if (it != final_plans->end()) intent = &it->second;
    } else if (v.is_cav && options_.share_intentions) {
      delivered = board_.latest(ego.id, v.id, step_);
      intent = delivered.get();
      const auto withdrawn = withdrawn_until_s_.find(v.id);
      if (intent && withdrawn != withdrawn_until_s_.end() && intent->plan_time_s <= withdrawn->second) intent = nullptr;
    }
    if (intent && time_s - intent->plan_time_s < horizon_s) {
      out.push_back(shift_intention(*intent, p.model, time_s, p.dt_s, p.horizon_steps));
      add_intention_margin(out.back(), time_s - intent->plan_time_s);
      following_gaps_.apply(out.back(), true, ego.l_lane, p.dt_s);
      if (shared) ++*shared;
      if (!final_plans && options_.on_neighbour)
        options_.on_neighbour(time_s, ego.id, v.id, NeighbourSource::kSharedIntention, intent->plan_time_s);
      continue;
    }
    const MotionClass motion = motion_class(v, ego.speed_preference_mps, BaselinePredictorParams{});
    out.push_back(modelled_neighbour(v, n.role, context, motion));
    following_gaps_.apply(out.back(), v.is_cav, ego.l_lane, p.dt_s);
    if (!final_plans && options_.on_prediction) options_.on_prediction(time_s, ego.id, n.role, motion, out.back());
    if (!final_plans && options_.on_neighbour)
      options_.on_neighbour(time_s, ego.id, v.id, NeighbourSource::kPrediction, std::nan(""));
  }
  return out;
}

void GnepPlanner::add_intention_margin(NeighbourTrajectory& nb, double age_s) const {
  if (intention_margin_.empty()) return;  // a zero model
  // An intention `age_s` old is that much further into its own horizon.
  const std::size_t n = nb.s_m.size();
  const std::size_t shift = static_cast<std::size_t>(std::max(0L, std::lround(age_s / options_.mpc.dt_s)));
  nb.extra_gap_behind_m.resize(n, 0.0);
  nb.extra_gap_ahead_m.resize(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double m = intention_margin_[std::min(k + shift, intention_margin_.size() - 1)];
    nb.extra_gap_behind_m[k] += m;
    nb.extra_gap_ahead_m[k] += m;
  }
}

WarmStart GnepPlanner::warm_start(const Memory& m, double time_s) const {
  const int T = options_.mpc.horizon_steps;
  const int shift = std::max(0, static_cast<int>(std::lround((time_s - m.plan_time_s) / options_.mpc.dt_s)));
  WarmStart w;
  // The previous plan shifted, its last command held: a feasible point of
  // this step's MIQP whenever its lane commands still satisfy (9), hence the
  // first incumbent; its sides steer the first dive.
  for (int k = 0; k < T; ++k) {
    const size_t from = static_cast<size_t>(std::min(k + shift, T - 1));
    w.u_l.push_back(m.last.u_l[from]);
    w.u_a.push_back(m.last.u_a[from]);
  }
  w.neighbour_ids = m.neighbour_ids;
  for (const auto& sides : m.last.sides) {
    std::vector<Side> shifted(static_cast<size_t>(T) + 1, Side::kNone);
    for (int k = 1; k <= T; ++k) shifted[k] = sides[static_cast<size_t>(std::min(k + shift, T))];
    w.sides.push_back(shifted);
  }
  return w;
}

WarmStart GnepPlanner::posted_plan_warm_start(const std::string& cav_id, const std::vector<double>& u_a,
                                              const std::vector<int>& u_l) const {
  const auto it = memory_.find(cav_id);
  if (it == memory_.end() || !it->second.has_plan) return plan_warm_start(u_a, u_l, {}, {});
  return plan_warm_start(u_a, u_l, it->second.neighbour_ids, it->second.last.sides);
}

void GnepPlanner::dump(const MpcProblem& pb, const std::string& id) const {
  if (options_.dump_directory.empty()) return;
  char name[64];
  std::snprintf(name, sizeof name, "step%06lld_", static_cast<long long>(step_));
  write_instance(options_.dump_directory + "/" + name + id + ".json", make_instance(pb));
}

CavPlan GnepPlanner::plan_one(const VehicleObservation& ego, const std::vector<VehicleObservation>& all,
                              double time_s) {
  int shared = 0;
  std::vector<NeighbourTrajectory> nbs = neighbours_of(ego, all, time_s, nullptr, &shared);
  std::vector<std::string> ids;
  for (const auto& nb : nbs) ids.push_back(nb.id);
  const MpcProblem pb = build_problem(ego, std::move(nbs));
  dump(pb, ego.id);
  auto mem_it = memory_.find(ego.id);
  const bool warm = mem_it != memory_.end() && mem_it->second.has_plan;
  const WarmStart ws = warm ? warm_start(mem_it->second, time_s) : WarmStart{};
  const GuardedSolution guarded = solve_guarded(*solver_, pb, warm ? &ws : nullptr, options_.lane_change_guard);
  if (options_.on_solve) options_.on_solve(pb, guarded.solution);
  return adopt(ego, pb, guarded, std::move(ids), shared, time_s);
}

CavPlan GnepPlanner::adopt(const VehicleObservation& ego, const MpcProblem& pb, const GuardedSolution& guarded,
                           std::vector<std::string> ids, int shared, double time_s) {
  const MpcParams& p = options_.mpc;
  const MpcSolution& sol = guarded.solution;
  CavPlan plan;
  plan.id = ego.id;
  plan.solve = sol.info;
  plan.planning_time_s = sol.info.solve_time_s;
  plan.lane_held = guarded.lane_held;
  plan.neighbours = static_cast<int>(ids.size());
  plan.shared_neighbours = shared;
  Intention& in = plan.intention;
  in.vehicle_id = ego.id;
  in.plan_time_s = time_s;
  in.dt_s = p.dt_s;
  in.length_m = ego.length_m;
  in.width_m = ego.width_m;
  std::vector<double> u_a;
  std::vector<int> u_l;
  if (!sol.u_a.empty()) {
    u_a = sol.u_a;
    u_l = sol.u_l;
    Memory& m = memory_[ego.id];
    m.has_plan = true;
    m.plan_time_s = time_s;
    m.last = sol;
    m.neighbour_ids = ids;
  } else {  // nothing from the solver: hold the lane, brake
    plan.fallback = true;
    u_a.assign(static_cast<size_t>(p.horizon_steps),
               std::max(p.u_a_min_mps2, std::min(options_.fallback_accel_mps2, p.u_a_max_mps2)));
    u_l.assign(static_cast<size_t>(p.horizon_steps), pb.previous_lane_command);
  }
  plan.neighbour_ids = std::move(ids);
  for (int k = 0; k < p.horizon_steps; ++k) in.controls.push_back(Control(u_a[k], u_l[k]));
  in.states = simulate(pb, u_a, u_l);
  Memory& memory = memory_[ego.id];
  memory.has_posted = true;
  memory.posted = in;
  plan.u_a_mps2 = u_a.front();
  plan.u_l = u_l.front();
  board_.post(in, step_, cav_ids_);
  return plan;
}

GnepPlanner::BestResponse GnepPlanner::best_response(const VehicleObservation& ego, const CavPlan& plan,
                                                     const std::vector<VehicleObservation>& all, double time_s,
                                                     const std::unordered_map<std::string, Intention>& final_plans) {
  BestResponse br;
  std::vector<NeighbourTrajectory> nbs = neighbours_of(ego, all, time_s, &final_plans, &br.shared);
  for (const auto& nb : nbs) br.ids.push_back(nb.id);
  br.problem = build_problem(ego, std::move(nbs));
  std::vector<double> u_a;
  std::vector<int> u_l;
  for (const Control& u : plan.intention.controls) {
    u_a.push_back(u(kUa));
    u_l.push_back(static_cast<int>(std::lround(u(kUl))));
  }
  // The posted plan is a feasible point of the re-solve: its first incumbent.
  const WarmStart posted_plan = posted_plan_warm_start(plan.id, u_a, u_l);
  br.guarded = solve_guarded(*solver_, br.problem, &posted_plan, options_.lane_change_guard);
  const FixedControlEvaluation posted = evaluate_fixed_controls(br.problem, u_a, u_l);
  const MpcSolution& best = br.guarded.solution;
  // The best response can only be better; a tiny negative difference is the
  // solver's optimality tolerance.
  if (has_solution(best.info.status) && posted.admissible) br.gain = std::max(0.0, posted.cost - best.info.objective);
  return br;
}

bool GnepPlanner::negotiates() const {
  // A round beyond the first answers the plans the others made this step, so
  // it needs them now: with a delayed or lossy channel (and for the baseline,
  // whose predictions do not change between rounds) there is one round.
  const V2vChannelOptions& c = options_.channel;
  return options_.share_intentions && options_.best_response_rounds > 1 && c.latency_steps == 0 &&
         c.loss_probability == 0.0;
}

NashGapReport GnepPlanner::iterate_best_responses(const std::vector<VehicleObservation>& all,
                                                  std::vector<CavPlan>& plans, double time_s) {
  const std::size_t n = plans.size();
  std::unordered_map<std::string, Intention> final_plans;
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) {
    final_plans[plans[i].id] = plans[i].intention;
    index[plans[i].id] = i;
  }
  // Whose MIQP holds whom: a CAV's answer can only change when the plan of a
  // CAV in its MIQP changes (the selection is fixed within the step).
  std::vector<std::vector<std::size_t>> dependents(n);
  for (std::size_t i = 0; i < n; ++i)
    for (const std::string& id : plans[i].neighbour_ids)
      if (const auto it = index.find(id); it != index.end()) dependents[it->second].push_back(i);
  std::vector<const VehicleObservation*> egos(n);
  for (std::size_t i = 0; i < n; ++i)
    egos[i] = &*std::find_if(all.begin(), all.end(), [&](const auto& v) { return v.id == plans[i].id; });

  const int cap = negotiates() ? options_.best_response_rounds : 1;
  std::vector<double> gap(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<bool> open(n, true);
  NashGapReport r;
  r.computed = true;
  int rounds = 0;
  for (;;) {
    // Gauss-Seidel over the CAVs whose answer may have changed: each one's
    // best response to the others' current plans is also its NI gap; it is
    // adopted only when it gains more than epsilon, and only while rounds
    // remain (the last pass measures).
    const bool may_adopt = rounds + 1 < cap;
    bool measured = false, adopted = false;
    double pass_max = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!open[i]) continue;
      open[i] = false;
      measured = true;
      BestResponse br = best_response(*egos[i], plans[i], all, time_s, final_plans);
      if (!std::isnan(br.gain)) pass_max = std::max(pass_max, br.gain);
      if (!(may_adopt && br.gain > options_.gne_epsilon)) {
        gap[i] = br.gain;
        continue;
      }
      const double earlier_s = plans[i].planning_time_s;
      plans[i] = adopt(*egos[i], br.problem, br.guarded, std::move(br.ids), br.shared, time_s);
      plans[i].planning_time_s += earlier_s;
      final_plans[plans[i].id] = plans[i].intention;
      gap[i] = 0.0;  // a best response to the current plans, until one of them changes
      for (std::size_t j : dependents[i]) open[j] = true;
      adopted = true;
      ++r.adopted;
    }
    if (!measured) break;
    ++rounds;
    r.round_max.push_back(pass_max);
    if (!adopted) break;
  }
  r.rounds = rounds;
  r.equilibrium = true;
  int counted = 0;
  for (double g : gap) {
    r.per_cav.push_back(g);
    if (std::isnan(g)) {
      ++r.unsolved;
      r.equilibrium = false;
      continue;
    }
    ++counted;
    r.max = std::max(r.max, g);
    r.mean += g;
    r.equilibrium = r.equilibrium && g <= options_.gne_epsilon;
  }
  if (counted > 0) r.mean /= counted;
  return r;
}

PlanningStepResult GnepPlanner::plan(double time_s, const std::vector<VehicleObservation>& vehicles) {
  std::set<std::string> ids;
  for (const auto& v : vehicles) {
    if (!ids.insert(v.id).second) throw std::invalid_argument("GnepPlanner::plan: duplicate vehicle id '" + v.id + "'");
    if (v.is_cav && !(v.speed_preference_mps > 0.0))
      throw std::invalid_argument("GnepPlanner::plan: CAV '" + v.id + "': speed_preference_mps must be > 0");
    if (!(v.accel_noise_band_mps2 >= 0.0 && v.accel_noise_band_mps2 <= limits::kMaxAccel_mps2))
      throw std::invalid_argument("GnepPlanner::plan: vehicle '" + v.id +
                                  "': accel_noise_band_mps2 must be >= 0 and within the acceleration limit");
  }
  // One index of this step's vehicles serves every CAV's selection.
  index_ = std::make_unique<NeighbourIndex>(vehicles, options_.mpc.num_lanes);
  contexts_.clear();  // every CAV's context before anyone plans this step
  cav_ids_.clear();
  for (const auto& v : vehicles) {
    if (v.is_cav) {
      cav_ids_.push_back(v.id);
      contexts_[v.id] = ego_context(v, time_s);
    } else if (memory_.count(v.id) > 0) {
      withdrawn_until_s_[v.id] = time_s;
    }
  }
  PlanningStepResult result;
  result.time_s = time_s;
  // Algorithm 1: each CAV in turn answers the intentions on the board.
  for (const auto& v : vehicles)
    if (v.is_cav) result.plans.push_back(plan_one(v, vehicles, time_s));
  if (options_.compute_nash_gap) result.nash_gap = iterate_best_responses(vehicles, result.plans, time_s);
  for (const CavPlan& p : result.plans) memory_[p.id].lane_command = p.u_l;  // now applied
  index_.reset();                                                            // it refers to `vehicles`
  ++step_;
  return result;
}

VehicleObservation advance_ideal(const VehicleObservation& v, const CavPlan& plan, const ModelParams& model,
                                 double dt_s) {
  const State x = propagate_ideal(model, to_state(v), plan.u_a_mps2, plan.u_l, dt_s);
  VehicleObservation out = v;
  out.s_m = x(kS);
  out.speed_mps = x(kV);
  out.accel_mps2 = x(kA);
  out.l_lane = x(kL);
  out.lateral_rate_lane_ps = x(kLdot);
  return out;
}

}  // namespace gnep::planner
