#include "quadarm/qp/qp_status.h"

namespace quadarm::qp {

const char* toString(QpStatus status) {
  switch (status) {
    case QpStatus::Solved:
      return "Solved";
    case QpStatus::Infeasible:
      return "Infeasible";
    case QpStatus::MaxIterations:
      return "MaxIterations";
    case QpStatus::InvalidInput:
      return "InvalidInput";
    case QpStatus::BudgetExhausted:
      return "BudgetExhausted";
  }
  return "Unknown";
}

}  // namespace quadarm::qp
