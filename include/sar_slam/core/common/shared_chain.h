// Persistent lists of shared_ptr links (a particle's trajectory, shared with its ancestors' and
// descendants'): releasing one must not recurse once per link. A link's default destructor
// releases its predecessor, whose destructor releases the next one, and so on: a chain of some
// 700 000 poses (19 hours of a 10 Hz laser) overflows an 8 MB stack, an unoptimised build's at
// about 35 000.
#pragma once

#include <memory>

namespace sar_slam::core {

/// Call from a link's destructor with its `previous` member (declared mutable for this): takes
/// over the links only this chain still holds, one at a time, so each is destroyed with an empty
/// `previous` and nothing recurses. A link other lists share stops the walk, and stays.
template <typename Link>
void ReleaseChain(std::shared_ptr<const Link>& previous) {
  std::shared_ptr<const Link> next = std::move(previous);
  while (next && next.use_count() == 1) next = std::move(next->previous);
}

}  // namespace sar_slam::core
