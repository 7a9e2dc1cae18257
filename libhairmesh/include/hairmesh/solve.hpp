// SPDX-License-Identifier: Apache-2.0
// Internal vertex placement (Yuksel et al. 2009, section 3.3): the internal vertices of a hair
// mesh are placed by minimising, with the root layer, the external vertices and any pinned
// vertex held fixed,
//
//   E = sum over bundles j, layers k, corners i of
//       || (V_{j,i}^{k+1} - V_{j,i}^k) - (V_{j,i+1}^{k+1} - V_{j,i+1}^k) ||^2,
//
// the difference of the hair directions along the two extruded edges of every side quad. The
// sum is taken literally: a side quad shared by two bundles appears in both bundles' sums.
// The sparse SPD system over the free vertices is assembled once per topology revision and pin
// set; a re-solve after positions change only rebuilds the right-hand side. It is solved by a
// preconditioned conjugate gradient that runs x, y and z together (the matrix is read once per
// iteration), warm-started from the current positions, in parallel, with a fixed reduction
// order: results are bitwise identical for any thread count. The default preconditioner,
// Layers, solves the layer Laplacians of the hair directions exactly (1 to a few iterations);
// Jacobi and Strand remain as options. See docs/solver.md.
#pragma once

#include <hairmesh/mesh.hpp>

#include <memory>
#include <vector>

namespace hairmesh {

// Outcome of an iterative solve (after OpenVDB's math::pcg::State).
struct SolveState {
    bool success = false;        // every solved coordinate reached the tolerance
    int iterations = 0;          // PCG iterations (the coordinates run in lockstep)
    // Max over coordinates of ||r|| / ||b||: the true residual r = b - A x, or the recursive
    // one where a rounding-error bound already proves the true one below the tolerance.
    double relativeError = 0.0;
    double absoluteError = 0.0;  // max over coordinates of ||b - A x|| (2-norm, mesh units)
};

// None; Jacobi (the diagonal, Eigen's default); Strand (sweeps along the strands with a
// diagonal layer scaling); Layers (the same sweeps with an exact sparse Cholesky solve of each
// layer's hair-direction Laplacian, factorised once per cached system: exact on meshes whose
// layers repeat one topology, so one iteration where Jacobi needs thousands, a few on others;
// the choice for interactive edits). docs/solver.md.
enum class Preconditioner : int { None = 0, Jacobi = 1, Strand = 2, Layers = 3 };

// What to do with free vertices whose position the energy does not determine. The energy is
// invariant to translating a whole layer component (vertices of one layer joined by face edges)
// when none of its vertices is fixed; such a component is under-constrained.
enum class UnderConstrainedRule : int {
    Fail = 0,          // throw Error(InvalidOperation) naming the component's vertices
    AnchorLowest = 1,  // pin the lowest-numbered vertex of each such component where it is
};

// Coordinates to solve; the others are left as they are.
enum Axis : uint32_t { AxisX = 1u << 0, AxisY = 1u << 1, AxisZ = 1u << 2, AxisAll = 7u };

struct SolveOptions {
    // Stop when ||b - A x|| <= tolerance * ||b|| for every solved coordinate (2-norms, with the
    // positions taken relative to the centre of the fixed vertices' bounding box).
    double tolerance = 1e-8;
    int maxIterations = 5000;
    // Extra fixed vertices (besides the root layer and the external vertices).
    std::vector<int32_t> pins;
    // Start from the current positions (true) or with every free vertex at the centre of the
    // fixed vertices' bounding box (false, a cold start).
    bool warmStart = true;
    Preconditioner preconditioner = Preconditioner::Layers;
    UnderConstrainedRule underConstrained = UnderConstrainedRule::Fail;
    uint32_t axes = AxisAll;
    // Called once per iteration from the calling thread; returning false cancels (Error
    // Cancelled, positions untouched).
    ProgressFn progress;
};

struct SolveResult {
    SolveState state;
    std::size_t freeVertices = 0;
    std::size_t fixedVertices = 0;
    std::vector<int32_t> anchored;  // vertices pinned by UnderConstrainedRule::AnchorLowest
    bool reusedSystem = false;      // the system came from the cache (no assembly)
    double assembleSeconds = 0.0;
    double solveSeconds = 0.0;      // right-hand side, PCG and write-back
};

// The SPD system A x = b over the free vertices, for inspection and for external solvers.
// Row i is vertex freeVertices[i]; positions are relative to origin.
struct InternalSystem {
    std::vector<int32_t> freeVertices;  // ascending mesh vertex ids
    std::vector<int64_t> rowOffsets;    // CSR, rows + 1
    std::vector<int32_t> columns;       // row indices (not vertex ids), ascending within a row
    std::vector<double> values;         // A = half the Hessian of E over the free vertices
    std::vector<Vec3> rhs;              // b for the mesh's current fixed positions
    std::vector<Vec3> start;            // the current free positions (the warm start)
    Vec3 origin{0.0};                   // solution position = origin + x
};

// A solver that keeps the assembled system of the last mesh topology (and pin set) it saw.
// Not thread-safe: use one per thread (the free functions below share a locked cache).
class HAIRMESH_API InternalSolver {
public:
    InternalSolver();
    ~InternalSolver();
    InternalSolver(InternalSolver&&) noexcept;
    InternalSolver& operator=(InternalSolver&&) noexcept;

    // Place the free vertices. Throws Error (InvalidArgument: NaN position or bad pin;
    // InvalidOperation: nothing free, or an under-constrained component under Rule::Fail;
    // Cancelled) and then leaves the mesh unchanged. Reaching maxIterations is no error: the
    // improved positions are written and state.success is false.
    SolveResult relax(HairMesh& mesh, const SolveOptions& options = {});
    // Move fixed vertices (root, external or pinned) to new positions, then relax. ids and
    // positions pair up; on error nothing moves. With no free vertex only the move happens.
    SolveResult moveExternal(HairMesh& mesh, Span<const int32_t> ids, Span<const Vec3> positions,
                             const SolveOptions& options = {});
    // The system relax() would solve for this mesh and options.
    InternalSystem system(const HairMesh& mesh, const SolveOptions& options = {});
    // Drop the cached system (its memory).
    void clear();

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

// The same through a process-wide cache of the two most recently used systems.
HAIRMESH_API SolveResult relaxInternal(HairMesh& mesh, const SolveOptions& options = {});
HAIRMESH_API SolveResult moveExternalVertices(HairMesh& mesh, Span<const int32_t> ids,
                                              Span<const Vec3> positions,
                                              const SolveOptions& options = {});
HAIRMESH_API InternalSystem internalSystem(const HairMesh& mesh, const SolveOptions& options = {});
HAIRMESH_API void releaseSolverCache();

} // namespace hairmesh
