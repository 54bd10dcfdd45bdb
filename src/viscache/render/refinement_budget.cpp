#include "viscache/render/refinement_budget.h"

#include <algorithm>
#include <cmath>

namespace viscache {

double RefinementBudget::share(int passesSinceView) {
    return kShare * std::min(1.0, double(kSettlePasses) / double(std::max(1, passesSinceView)));
}

int RefinementBudget::stepsBeforePass(double lastPassSeconds, double stepSeconds) {
    ++m_passes;
    if (!(stepSeconds > 0.0)) return 0;
    // Unspent time is kept for later passes, but no more than one pass's most steps.
    m_seconds = std::min(m_seconds + share(m_passes) * std::max(0.0, lastPassSeconds),
                         kMaxSteps * stepSeconds);
    if (m_seconds < stepSeconds) return 0;
    return int(std::min(double(kMaxSteps), std::floor(m_seconds / stepSeconds)));
}

}  // namespace viscache
