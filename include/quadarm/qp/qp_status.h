#pragma once
// Outcome of a QP or HQP solve. Every value other than Solved means the returned point must not be
// used as an optimum: the caller falls back (see wbc/safety).

namespace quadarm::qp {

enum class QpStatus {
  Solved,         // KKT conditions hold to the solver's tolerances.
  Infeasible,     // The constraints admit no point (detected by the dual method's unbounded dual).
  MaxIterations,  // The iteration cap was hit; the point is not optimal.
  InvalidInput,   // Wrong dimensions, non-finite data, an indefinite Hessian, or no setup().
  // HqpSolver only: the solve's iteration budget (HqpSettings::iteration_budget) ran out before
  // this level was solved. Deterministic (counted in active-set iterations, not in time).
  BudgetExhausted,
};

// "Solved", "Infeasible", "MaxIterations", "InvalidInput" or "BudgetExhausted"; static storage,
// allocates nothing.
const char* toString(QpStatus status);

}  // namespace quadarm::qp
