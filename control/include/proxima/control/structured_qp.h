#ifndef PROXIMA_CONTROL_STRUCTURED_QP_H_
#define PROXIMA_CONTROL_STRUCTURED_QP_H_

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "proxima/control/internal/box_barrier.h"
#include "proxima/control/internal/stage_transition.h"

namespace proxima {

/// Stage k of the optimal-control QP
///   min  sum_k 1/2 x_k'Q x_k + q'x_k + 1/2 u_k'R u_k + r'u_k
///        + 1/2 x_N'Q_N x_N + q_N'x_N
///   s.t. x_{k+1} = A x_k + B u_k + b,  x_0 given,  lower <= u_k <= upper,
///        and boxes on the states x_1..x_N (hard or soft; see Box).
/// Bounds may be infinite.
template <int NX, int NU>
struct QpStage {
  Eigen::Matrix<double, NX, NX> Q = Eigen::Matrix<double, NX, NX>::Zero();
  Eigen::Matrix<double, NX, 1> q = Eigen::Matrix<double, NX, 1>::Zero();
  Eigen::Matrix<double, NU, NU> R = Eigen::Matrix<double, NU, NU>::Identity();
  Eigen::Matrix<double, NU, 1> r = Eigen::Matrix<double, NU, 1>::Zero();
  Eigen::Matrix<double, NX, NX> A = Eigen::Matrix<double, NX, NX>::Identity();
  Eigen::Matrix<double, NX, NU> B = Eigen::Matrix<double, NX, NU>::Zero();
  Eigen::Matrix<double, NX, 1> b = Eigen::Matrix<double, NX, 1>::Zero();
  Eigen::Matrix<double, NU, 1> lower =
      Eigen::Matrix<double, NU, 1>::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Matrix<double, NU, 1> upper =
      Eigen::Matrix<double, NU, 1>::Constant(std::numeric_limits<double>::infinity());
};

enum class QpStatus {
  kSolved,            ///< KKT conditions met to the tolerance
  kIterationLimit,    ///< the interior point ran out of iterations
  kInfeasible,        ///< a lower bound exceeds its upper bound (or is NaN)
  kNumericalFailure,  ///< a factorisation failed or a value is not finite
};
std::string QpStatusName(QpStatus status);

struct QpOptions {
  int max_iterations = 100;
  /// On the KKT residuals and the duality measure, relative to 1 + the
  /// largest linear term (q, r, b) of the problem.
  double tolerance = 1e-9;
  /// Once the interior point meets the tolerance, solve the equality QP of
  /// its active bounds (inputs and states held on them, see warm_start) by
  /// one more Riccati recursion and keep that solution where it is feasible
  /// with multipliers of the right sign: it is then the QP's exact solution
  /// (KKT to roundoff; a free state may pass its bound by the primal
  /// tolerance 1e-9 relative to 1 + |x|), where the interior point's sits a
  /// little inside the bounds it should touch. polished() says whether it
  /// was kept.
  bool polish = true;
  /// Solve() first tries the active bounds of the last solution
  /// (ShiftActiveSet moves them with a receding horizon; without one, no
  /// bound at all, i.e. the unconstrained solution): inputs held on
  /// their bounds, state components held on theirs (an equality on x_{k+1}
  /// that stage k's free inputs meet) or beyond a soft one (its penalty
  /// then a quadratic). If the equality QP of that set is feasible with
  /// multipliers of the right sign (a soft bound's no larger than its l1),
  /// it is the exact solution, found by one Riccati recursion and no
  /// interior point iteration (iterations() 0); where it is not, the set
  /// changes (a violated bound held, of consecutive nodes past a state's
  /// bound the most violated first; a negative multiplier's released; a
  /// soft bound whose multiplier exceeds l1 passed), each change one more
  /// recursion over the stages up to the last one it touched, within
  /// active_set_budget, before the interior point runs. Where a state
  /// equality is not met by its stage's free inputs (say the thrust held on
  /// its bound and a height equality), the hold is released. The interior
  /// point then starts from the last interior-point solution's multipliers
  /// and slacks (shifted with the set), and from the usual start if that
  /// fails to converge.
  bool warm_start = true;
  /// The work the changes of warm_start's set may take before the
  /// interior point runs, in full Riccati recursions with their sweeps (0:
  /// the set as remembered or nothing). The default is about what a
  /// warm-started interior point costs (12-16 iterations of a
  /// factorisation and two solves each), so that a set that does not
  /// settle costs at most twice the better of the two. On a soft height
  /// bound the set is degenerate (the held arc's nodes sit on the bound
  /// with multipliers near zero) and a shifted set takes 5-30 changes,
  /// each a near-full recursion; the measurements behind the default are
  /// in docs/controller.md.
  int active_set_budget = 30;
  bool IsValid(std::string* error) const;
};

/// Solves the QP above by a primal-dual interior point (Mehrotra
/// predictor-corrector) whose Newton systems are solved by a Riccati
/// recursion over the stages: O(N (NX + NU)^3) per iteration, no dense KKT
/// matrix. Each box's slacks, multipliers and soft violations are
/// eliminated stage-wise (BoxBarrier), leaving diagonals on the stage
/// Hessians. All storage is allocated at construction; Solve() allocates
/// nothing.
template <int NX, int NU>
class StructuredQpSolver {
 public:
  using StateVector = Eigen::Matrix<double, NX, 1>;
  using InputVector = Eigen::Matrix<double, NU, 1>;
  using StateMatrix = Eigen::Matrix<double, NX, NX>;

  StructuredQpSolver(int horizon, QpOptions options = {});

  /// The problem data, filled by the caller: stages 0..N-1 and the terminal
  /// cost (Q_N, q_N).
  std::vector<QpStage<NX, NU>>& stages() { return stages_; }
  const std::vector<QpStage<NX, NU>>& stages() const { return stages_; }
  StateMatrix& terminal_Q() { return terminal_Q_; }
  StateVector& terminal_q() { return terminal_q_; }
  const StateMatrix& terminal_Q() const { return terminal_Q_; }
  const StateVector& terminal_q() const { return terminal_q_; }
  /// The box on x_k, k = 1..N (x_0 is given); none by default.
  Box<NX>& state_box(int k) { return state_boxes_.at(k); }
  const Box<NX>& state_box(int k) const { return state_boxes_.at(k); }

  /// Solves from x_0 = x0. On kSolved, x(k), u(k), and the multipliers are
  /// the optimum.
  QpStatus Solve(const StateVector& x0);

  /// The unconstrained (bounds ignored) solution by one Riccati recursion.
  QpStatus SolveUnconstrained(const StateVector& x0);

  /// SolveUnconstrained in two phases, for real-time iterations: everything
  /// that does not depend on x0 (the factorisation and the backward pass),
  /// then the forward sweep from x0, O(N (NX + NU)^2).
  QpStatus PrepareUnconstrained();
  void FeedbackUnconstrained(const StateVector& x0);
  /// True if every input and state of the current solution is within its
  /// bounds (soft ones included): the unconstrained solution is then the QP's.
  bool WithinBounds() const;

  /// The real-time iteration's two phases, for a sequence of related QPs
  /// (QpOptions::warm_start): Prepare() does what does not depend on x0,
  /// the equality QP of the remembered active set where there is one
  /// (ShiftActiveSet), else the unconstrained recursion; Feedback(x0) then
  /// needs a forward sweep where the set still holds (checked: KKT exact),
  /// else the unconstrained solution where no bound binds, else Solve().
  QpStatus Prepare();
  QpStatus Feedback(const StateVector& x0);
  /// Whether the last Feedback() met a binding bound.
  bool constraints_active() const { return constraints_active_; }

  /// For a receding horizon: stage k's remembered active set (and the last
  /// interior-point iterate's multipliers and slacks) becomes stage
  /// k + stages' (the last stages repeat the last one), the guess the next
  /// Solve() tries first (QpOptions::warm_start). The active set's last two
  /// stages keep theirs: they follow the horizon's end.
  void ShiftActiveSet(int stages);

  const StateVector& x(int k) const { return x_[k]; }
  const InputVector& u(int k) const { return u_[k]; }
  /// Multiplier of the dynamics x_k = A x_{k-1} + ... (k >= 1).
  const StateVector& costate(int k) const { return nu_[k]; }
  /// Multipliers of the lower and upper input bounds of stage k.
  const InputVector& lower_multiplier(int k) const { return input_barriers_[k].multiplier(0); }
  const InputVector& upper_multiplier(int k) const { return input_barriers_[k].multiplier(1); }
  /// Multipliers of the lower and upper bounds of x_k (k = 1..N), and the
  /// violations of its soft bounds (zero for hard ones).
  const StateVector& state_lower_multiplier(int k) const {
    return state_barriers_[k].multiplier(0);
  }
  const StateVector& state_upper_multiplier(int k) const {
    return state_barriers_[k].multiplier(1);
  }
  const StateVector& state_lower_violation(int k) const { return state_barriers_[k].violation(0); }
  const StateVector& state_upper_violation(int k) const { return state_barriers_[k].violation(1); }
  /// Feedback gain K_k and feed-forward k_k of the last Riccati recursion
  /// (u_k = K_k x_k + k_k for the unconstrained problem).
  const Eigen::Matrix<double, NU, NX>& gain(int k) const { return gain_[k]; }
  const InputVector& feedforward(int k) const { return feedforward_[k]; }
  int iterations() const { return iterations_; }
  /// How many changes of an active set the last Solve() or Feedback()
  /// made: of the remembered one (QpOptions::warm_start; 0 where it held as
  /// shifted) and of the polish's.
  int active_set_changes() const { return active_set_changes_; }
  /// Whether the last Solve() or Feedback() ended on the exact solution of
  /// its active set (the polish or the warm start).
  bool polished() const { return polished_; }
  int horizon() const { return horizon_; }

 private:
  // Reads the structure of each stage's A into transitions_, for every
  // product with A until the next problem.
  void ClassifyTransitions();
  // Factorises the Riccati recursion, with the barriers' diagonals added to
  // the stage Hessians or not.
  bool Factorize(bool with_barrier);
  // The factorisation of the equality QP of the held set (fixed_ and
  // held_state_): held inputs leave the stage Hessians, a soft bound passed
  // adds its penalty's curvature, a state held on its bound is eliminated
  // from its stage's input minimisation (EliminateHeldStates). Stages
  // `last_stale` down to 0 alone where those above kept their factors
  // (horizon_: all, the terminal cost included).
  bool FactorizeHeld(int last_stale);
  // Stage k's equalities on the components of x_{k+1} held on a bound, E u
  // + F x + f = 0 (E, F those rows of B, A): with the input Hessian's
  // inverse and the gain of the inputs alone in place, the constrained gain,
  // and what the backward pass and sweep need for the feed-forward and the
  // multipliers. False where the stage's free inputs cannot meet them.
  bool EliminateHeldStates(int k);
  // Solves the LQ problem with linear terms (lin_x, lin_u), dynamics offsets
  // and initial state on the current factorisation.
  void RiccatiSolve(const std::vector<StateVector>& lin_x, const std::vector<InputVector>& lin_u,
                    const std::vector<StateVector>& offset, const StateVector& x_init,
                    std::vector<StateVector>* xs, std::vector<InputVector>* us,
                    std::vector<StateVector>* costates);
  void BackwardPass(const std::vector<StateVector>& lin_x, const std::vector<InputVector>& lin_u,
                    const std::vector<StateVector>& offset);
  // The backward pass of the held set, from stage `last_stale` down
  // (FactorizeHeld's).
  void BackwardPassHeld(const std::vector<StateVector>& offset, int last_stale);
  // A held soft bound's penalty on x_k beyond it: its curvature and its
  // gradient at x = 0 (zero where not passed).
  StateVector HeldPenaltyCurvature(int k) const;
  StateVector HeldPenaltySlope(int k) const;
  // QpOptions::polish on the interior point's converged iterate.
  bool Polish();
  // The equality QP of the inputs held in fixed_: its factorisation and
  // backward pass (independent of x0), then from x_[0] the forward sweep
  // and the check, which keeps the solution where it is feasible with
  // multipliers of the right sign (the QP's solution, kOptimal) and else
  // changes the set (kChanged) or gives up (kFailed: a state bound binds).
  // PrepareHeld(last_stale) refactorises stages last_stale..0 alone.
  enum class HeldOutcome { kOptimal, kChanged, kFailed };
  bool PrepareHeld(int last_stale);
  HeldOutcome SweepHeld();
  // Changes the set while the outcome is kChanged, each change one Riccati
  // recursion over the stages up to the last one it touched (SweepHeld's
  // last_stale_: the later stages' factors and costs-to-go do not depend
  // on it) and a sweep, within QpOptions::active_set_budget. True on
  // kOptimal.
  bool ContinueActiveSet(HeldOutcome outcome);
  bool SolveActiveSet();
  // ShiftActiveSet leaves the modes of the last two stages' inputs and of
  // x_(N-1), x_N in place. On the closed loop held on a soft height bound
  // the shifted set then holds without a change on most steps (the
  // feedback's median 22 -> 5 us); one stage gains nothing, three lose on
  // the state kept past the bound.
  static constexpr int kEndAlignedStages = 2;
  // How far (relative to 1 + |value|) a free input may pass a bound
  // before the sweep holds it: the sweep's roundoff.
  static constexpr double kHeldSlack = 1e-12;
  // The same for a state (and how far a state held past a soft bound may
  // come back inside it before it is held on it), a primal tolerance: a
  // bound's arc alternates between held nodes and nodes that graze the
  // bound by 1e-11 to 1e-8 (the sampled double integrator's zero at -1 makes
  // a run of held heights ring), and holding those costs a change each.
  static constexpr double kStateHeldTolerance = 1e-9;
  // fixed_ from the remembered active set (QpOptions::warm_start); false
  // if there is none or it holds nothing.
  bool HoldRememberedActiveSet();
  // Frees every input and state component (the empty set).
  void HoldNothing();
  // Input i of stage k held on its bound `side` (-1 lower, +1 upper): the
  // bound, or NaN (free) for side 0 or an infinite bound.
  double HeldBound(int k, int i, int side) const;
  // Component i of x_k's hold as the box allows it: free where the bound is
  // infinite, on the bound where it is hard.
  int HeldStateMode(int k, int i, int mode) const;
  // Component i of x_k's hold at the interior point's iterate.
  int IterateStateMode(int k, int i) const;
  // Sets the held state components of stage k's equalities from held_state_.
  void CollectHeldStates(int k);
  // Before SweepHeld's check: of each run of consecutive free nodes past
  // the same side of a component's bound, the one node the check holds
  // (violation_peak_): the node most past it, or, where the run borders a
  // node held on that bound, the node midway between the peak and that
  // node. Holding the whole run at once, on a state of relative degree 2
  // like the height, starts the held arc where the trajectory crosses the
  // bound with nonzero speed: the equalities then reverse the speed at
  // every node, their multipliers alternate in sign and the changes that
  // follow alternate too, until the budget runs out. The most violated
  // node is where the trajectory turns, and its neighbours follow in later
  // changes as the solution asks (an exchange method's rule). With the
  // state 1 cm past a soft bound at every step the feedback's p90 fell
  // from 442 to 25 us and its p99 from 616 to 43 (fixed 2,000-step
  // sequence; under a budget of three recursions). Where a held arc grows
  // towards the peak, the peak's hold takes a negative multiplier and the
  // arc's entry is then found one node per change; the midpoint halves that
  // walk (measured in docs/controller.md).
  void MarkViolationPeaks();
  // SweepHeld's check of x_k's holds (changing them where not optimal);
  // true if none changed.
  bool CheckHeldStates(int k);
  // Takes an optimal held set as the solution (no interior-point iteration).
  QpStatus AcceptActiveSet();
  // The interior point on barriers already set up: from the last
  // interior-point iterate where there is one (QpOptions::warm_start), and
  // from the usual start where that does not converge.
  QpStatus SolveInteriorPoint(const StateVector& x0);
  // The interior point from Initialize()'s start, or with the barriers from
  // the saved iterate (`from_previous`).
  QpStatus RunInteriorPoint(const StateVector& x0, bool from_previous);
  // Remembers the solution's active input bounds (active_set_).
  void RecordActiveSet();
  void ForwardSweep(const std::vector<StateVector>& offset, const StateVector& x_init,
                    std::vector<StateVector>* xs, std::vector<InputVector>* us,
                    std::vector<StateVector>* costates);
  // Reads the bounds into the barriers; false if one is infeasible.
  bool SetupBarriers();
  // The starting point: inputs strictly inside their bounds, states on the
  // dynamics, unit multipliers.
  void Initialize(const StateVector& x0);
  // KKT residuals; returns the largest of the barriers' own residuals.
  double ComputeResiduals();
  double StepLength() const;
  double DualityMeasure(double alpha) const;
  // One Newton direction for the centring target sigma_mu (with Mehrotra's
  // corrector from the previous direction if `corrector`).
  void NewtonDirection(double sigma_mu, bool corrector);

  int horizon_;
  QpOptions options_;
  std::vector<QpStage<NX, NU>> stages_;
  StateMatrix terminal_Q_ = StateMatrix::Zero();
  StateVector terminal_q_ = StateVector::Zero();
  std::vector<Box<NX>> state_boxes_;  // index k = 1..N

  // Iterates.
  std::vector<StateVector> x_, nu_;
  std::vector<InputVector> u_;
  std::vector<BoxBarrier<NU>> input_barriers_;
  std::vector<BoxBarrier<NX>> state_barriers_;  // index k = 1..N
  // Residuals, the barriers' condensed terms and Newton steps.
  std::vector<StateVector> res_x_, res_x_mod_, res_dyn_, dx_, dnu_, state_diagonal_;
  std::vector<InputVector> res_u_, res_u_mod_, du_, input_diagonal_;
  // Riccati recursion; each stage's A classified (ClassifyTransitions) when
  // a problem's solve or preparation starts.
  std::vector<internal::StageTransition<NX>> transitions_;
  std::vector<StateMatrix> P_;
  std::vector<StateVector> p_;
  std::vector<Eigen::Matrix<double, NU, NX>> gain_;
  std::vector<InputVector> feedforward_;
  std::vector<Eigen::Matrix<double, NU, NU>> input_hessian_inverse_;  // by its Cholesky factor
  // Polish: each input's value where its bound binds (NaN where free), and
  // the fixed factorisation's R + B'PB and B'PA.
  std::vector<InputVector> fixed_;
  std::vector<Eigen::Matrix<double, NU, NU>> fixed_hessian_;
  std::vector<Eigen::Matrix<double, NU, NX>> fixed_cross_;
  // Per stage and input: -1 on its lower bound, +1 on its upper, 0 free.
  std::vector<Eigen::Matrix<int, NU, 1>> active_set_;
  // Per component of x_k (k = 1..N), held and remembered: free, on a bound
  // (an equality), or beyond a soft one (its penalty a quadratic there).
  enum StateMode : int {
    kBeyondLower = -2,
    kOnLower = -1,
    kFree = 0,
    kOnUpper = 1,
    kBeyondUpper = 2
  };
  std::vector<Eigen::Matrix<int, NX, 1>> held_state_, state_active_set_;
  // Per component of x_k: -1 or +1 where x_k is its run's node most past
  // the lower or upper bound (MarkViolationPeaks), else 0.
  std::vector<Eigen::Matrix<int, NX, 1>> violation_peak_;
  // The last stage whose held-set factorisation SweepHeld's changes made
  // stale (-1: none): an input held or freed at stage k stales stage k, a
  // state hold changed on x_k stages k (its penalty in P_k) and k - 1 (its
  // equality), horizon_ the terminal cost.
  int last_stale_ = -1;
  int active_set_changes_ = 0;
  // Stage k's equalities on x_{k+1} (EliminateHeldStates): their count and
  // components, W = H^-1 E' over the free inputs, (E W)^-1, and the
  // multipliers lambda = G x_k + g (gain and offset); the first count rows
  // (columns of W) are the equalities', the rest zero.
  std::vector<int> held_count_;
  std::vector<Eigen::Matrix<int, NX, 1>> held_components_;
  std::vector<Eigen::Matrix<double, NU, NX>> held_direction_;
  std::vector<StateMatrix> held_inverse_, held_multiplier_gain_;
  std::vector<StateVector> held_multiplier_offset_;
  bool has_active_set_ = false;
  bool held_prepared_ = false;  // Prepare() factorised the remembered set
  bool constraints_active_ = false;
  int iterations_ = 0;
  bool polished_ = false;
  int num_inequalities_ = 0;
  // Whether a state box bounds anything (SetupBarriers): else the
  // active-set method skips the states.
  bool state_bounded_ = false;
  // The last interior-point solution's barrier iterates, the next interior
  // point's start: stage k's is at min(k + iterate_shift_, last), the shift
  // that ShiftActiveSet accumulated since they were saved.
  std::vector<typename BoxBarrier<NU>::Iterate> previous_input_iterate_;
  std::vector<typename BoxBarrier<NX>::Iterate> previous_state_iterate_;  // index k = 1..N
  int iterate_shift_ = 0;
  bool has_previous_iterate_ = false;
};

extern template class StructuredQpSolver<6, 4>;

}  // namespace proxima

#endif  // PROXIMA_CONTROL_STRUCTURED_QP_H_
