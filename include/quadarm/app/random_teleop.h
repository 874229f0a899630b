#pragma once
// Seeded random operator input, the way we soak the controller: a random_teleop event becomes
// end-effector twists of random direction and size (up to the maxima), each held for a random
// time, some of them zero (the operator lets go), and pushes at random times on the hand (any
// direction) and on the trunk (horizontal). The same seeds give the same events.
#include <vector>

#include "quadarm/app/scenario.h"

namespace quadarm::app {

// The events of one random_teleop event, for the run's seed (mixed into the event's own seed).
std::vector<TimelineEvent> expandRandomTeleop(const TimelineEvent& event, unsigned run_seed);

// The timeline with every random_teleop event replaced by its events, sorted by time.
std::vector<TimelineEvent> expandTimeline(const std::vector<TimelineEvent>& timeline,
                                          unsigned run_seed);

}  // namespace quadarm::app
