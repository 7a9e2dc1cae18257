// SPDX-License-Identifier: Apache-2.0
// Internals of the internal-vertex solve: the assembled system and the block PCG.
#pragma once

#include <hairmesh/solve.hpp>

#include "core/mesh_data.hpp"
#include "solve/layers.hpp"

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace hairmesh {
namespace internal {

// Rows per reduction chunk. Fixed (never derived from the thread count), so the order of every
// floating-point sum is the same however many threads run: results are bitwise reproducible.
constexpr std::size_t kSolveChunk = 1024;

// The layer preconditioner of a system, factorised on first use (a cached system is shared by
// threads, hence call_once). ok is false when a layer Laplacian was not positive definite.
struct LazyLayers {
    std::once_flag once;
    bool ok = false;
    LayerPreconditioner pc;
};

// Work arrays of a solve, kept with the cached system so that a re-solve after an edit does not
// allocate (and page-fault) tens of megabytes; a solve that finds them in use by another thread
// allocates its own. Contents between solves are meaningless: everything is written before it
// is read.
struct PcgWorkspace {
    std::vector<double> B, X, R, P, Q, Z, T, partial;
    std::vector<LayerReal> scratch;
};
struct SharedWorkspace {
    std::mutex mutex;
    PcgWorkspace ws;
};

// The assembled system for one topology revision, pin set and rule. Entries of A are small
// integers (sums of +-1 per side quad), so they are stored exactly as int8 when they fit (the
// usual case) or as float otherwise; that keeps the matrix read of an iteration small.
struct SolveSystem {
    // Cache key.
    uint64_t revision = 0;
    std::size_t vertexCount = 0;
    std::vector<int32_t> pins;  // sorted, unique
    UnderConstrainedRule rule = UnderConstrainedRule::Fail;

    std::vector<int32_t> freeVertices;  // row -> vertex, ascending
    std::size_t fixedCount = 0;
    std::vector<int32_t> anchored;

    // A over the free vertices (diagonal included), CSR.
    std::vector<int64_t> rowPtr;
    std::vector<int32_t> cols;
    std::vector<int8_t> vals8;  // used when small
    std::vector<float> valsF;   // used otherwise
    bool small = true;
    std::vector<double> invDiag;
    // For the rounding bound of the recursive residual (pcg.cpp): the largest sum of |A_ij|
    // over a row and the most non-zeros in a row.
    double maxRowAbs = 0.0;
    int64_t maxRowLength = 0;

    // Strand preconditioner M = D^T W D: D takes positions to the rows' own hair-direction
    // edges (x_v - x_parent(v), the parent's term dropped when it is fixed), W is diagonal.
    std::vector<int32_t> freeParent;  // row of the parent, -1 when the parent is fixed
    std::vector<int32_t> byLayer;     // rows ordered by layer (ascending), then by row
    std::vector<int64_t> layerPtr;    // byLayer ranges per layer present
    std::vector<double> invWeight;    // W^-1
    std::vector<int64_t> childPtr;    // free children of each row, CSR
    std::vector<int32_t> childRows;

    std::shared_ptr<LazyLayers> layers = std::make_shared<LazyLayers>();
    std::shared_ptr<SharedWorkspace> workspace = std::make_shared<SharedWorkspace>();

    // Coupling to the fixed vertices: b = -sum_j A_ij x_j over fixed j.
    std::vector<int64_t> fixPtr;
    std::vector<int32_t> fixCols;  // vertex ids
    std::vector<float> fixVals;
    std::vector<int32_t> coupledFixed;  // the fixed vertices that appear in fixCols, ascending

    std::size_t rows() const { return freeVertices.size(); }
    std::size_t bytes() const;
};

// Assemble the system. Throws Error(InvalidArgument) on a bad pin and, under Rule::Fail,
// Error(InvalidOperation) naming an under-constrained component.
SolveSystem assemble(const MeshData& m, const std::vector<uint8_t>& externalMask,
                     const std::vector<int32_t>& sortedPins, UnderConstrainedRule rule);

struct PcgControl {
    double tolerance = 1e-8;
    int maxIterations = 1000;
    bool jacobi = true;
    bool strand = false;
    const LayerPreconditioner* layers = nullptr;  // with strand: L^-1 instead of W^-1
    PcgWorkspace* workspace = nullptr;             // reused arrays (a local set when null)
    bool paddedX = false;                          // X has one readable double past 3 n
    const ProgressFn* progress = nullptr;
};

// Solve A X = B for the given columns (a subset of x, y, z) of interleaved n x 3 arrays.
// X holds the start and receives the result; columns not in axes are untouched. Throws
// Error(Cancelled) when progress returns false (X is then partly updated: callers work on a
// copy).
SolveState blockPcg(const SolveSystem& s, const double* B, double* X, uint32_t axes,
                    const PcgControl& control);

// Y = A X for all three columns (used for the true residual and by tests of the kernels).
void multiply(const SolveSystem& s, const double* X, double* Y);

} // namespace internal
} // namespace hairmesh
