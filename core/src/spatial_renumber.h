// renumberForLocality (reconstruct_stages.h) with the storage of its scatter
// handed back for the circumcentres that come next (spatial_renumber.cpp).
#pragma once

#include <vector>

#include "reconstruct_stages.h"

namespace crustfill {

// As renumberForLocality above, with `storage` as the target of its
// scatter: returned with a capacity of at least 3 * order.numFinite (what
// finiteCircumcenters gives its `centers`), its values unspecified, the
// first 16 bytes a tetrahedron written. Passing it to finiteCircumcenters as
// `centers` (which then keeps the block: it fits) reuses those pages instead
// of writing as many fresh ones: a page's first write is a kernel fault, and
// wasm memory cannot be populated ahead or backed by huge pages. Same
// renumbering, same output.
void renumberForLocality(const double* xyz, size_t numPoints, TetMesh& tets,
                         std::vector<double>& localXyz, LocalOrder& order, unsigned threads,
                         std::vector<double>& storage);

}  // namespace crustfill
