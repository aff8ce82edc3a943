// The renumbering that hands its scatter's storage to the circumcentres
// (spatial_renumber.h): the same renumbered mesh, order and local points as
// the renumbering with a storage of its own, and circumcentres written into
// the handed-over block (which finiteCircumcenters keeps) equal to those
// computed into a fresh vector. Also where the block is larger than the
// centres need (few points: more hull tetrahedra than finite ones) and with
// merged duplicates.
#include <gtest/gtest.h>

#include <cstring>
#include <numeric>
#include <vector>

#include "crustfill/crustfill.h"
#include "reconstruct_stages.h"
#include "spatial_renumber.h"
#include "surface_samplers.h"

namespace crustfill {
namespace {

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Renumbers the Delaunay mesh of `xyz` both ways and checks they agree.
void expectSameRenumbering(const std::vector<double>& xyz) {
  const size_t n = xyz.size() / 3;
  TetMesh own;
  ASSERT_TRUE(delaunay3d(xyz.data(), n, DelaunayOptions(), own).ok());
  TetMesh handed = own;
  std::vector<double> ownLocal, handedLocal;
  LocalOrder ownOrder, handedOrder;
  renumberForLocality(xyz.data(), n, own, ownLocal, ownOrder);
  std::vector<double> storage;
  renumberForLocality(xyz.data(), n, handed, handedLocal, handedOrder, 1, storage);

  EXPECT_EQ(handed.tetVerts, own.tetVerts);
  EXPECT_EQ(handed.tetNeighbors, own.tetNeighbors);
  EXPECT_EQ(handed.numPoints, own.numPoints);
  EXPECT_TRUE(handed.representative.empty());
  EXPECT_EQ(handedOrder.toInput, ownOrder.toInput);
  EXPECT_EQ(handedOrder.fromInput, ownOrder.fromInput);
  EXPECT_EQ(handedOrder.numFinite, ownOrder.numFinite);
  EXPECT_TRUE(sameBits(handedLocal, ownLocal));
  // A valid tetrahedralization of the local points (all distinct, each its
  // own representative), finite tetrahedra first.
  TetMesh check = handed;
  check.representative.resize(check.numPoints);
  std::iota(check.representative.begin(), check.representative.end(), 0u);
  const Result valid = validateTetMesh(handedLocal.data(), check.numPoints, check, true);
  EXPECT_TRUE(valid.ok()) << valid.message;
  for (size_t t = 0; t < handed.numTets(); ++t)
    EXPECT_EQ(isInfiniteTet(handed, t), t >= handedOrder.numFinite) << "tet " << t;

  ASSERT_GE(storage.capacity(), 3 * handedOrder.numFinite);
  const double* block = storage.data();
  finiteCircumcenters(handedLocal.data(), handed, handedOrder.numFinite, storage);
  EXPECT_EQ(storage.data(), block) << "finiteCircumcenters moved the handed-over block";
  std::vector<double> fresh;
  finiteCircumcenters(ownLocal.data(), own, ownOrder.numFinite, fresh);
  EXPECT_TRUE(sameBits(storage, fresh));
}

TEST(RenumberStorage, SameRenumberingAndCircumcentresOnASampledTorus) {
  expectSameRenumbering(testing::sampleTorus(0.08).xyz);
}

TEST(RenumberStorage, SameRenumberingWhenTheBlockIsLargerThanTheCentres) {
  // A cube's corners and centre: 12 finite tetrahedra, 12 hull ones, so the
  // scatter's 4 words per tetrahedron are more than 3 doubles per finite one.
  std::vector<double> xyz;
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) xyz.push_back(((i >> k) & 1) ? 1.0 : 0.0);
  xyz.insert(xyz.end(), {0.5, 0.5, 0.5});
  expectSameRenumbering(xyz);
}

TEST(RenumberStorage, SameRenumberingWithMergedDuplicates) {
  std::vector<double> xyz = testing::sampleSphere(0.15).xyz;
  const size_t n = xyz.size() / 3;
  for (size_t p = 0; p < n; p += 7)
    xyz.insert(xyz.end(), {xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2]});
  expectSameRenumbering(xyz);
}

}  // namespace
}  // namespace crustfill
