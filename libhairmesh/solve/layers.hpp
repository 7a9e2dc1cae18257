// SPDX-License-Identifier: Apache-2.0
// The layer preconditioner of the internal-vertex solve: M = D^T L D, with D the hair-direction
// map of the free vertices (x_v - x_parent(v), the parent's term dropped when it is fixed) and L
// the layer Laplacians of those hair directions (Dirichlet where a neighbour is fixed), each
// factorised exactly by a sparse Cholesky. M leaves out only the pull of fixed vertices whose
// parent is free (the tips of internal strands), so on a mesh whose layers repeat one topology
// M^-1 A has two eigenvalues (1 and layers + 1).
//
// That left-out term is exactly added back when the free rows form a uniform stack: one group
// of K layers chained strand by strand (position q of layer m is the only free child of
// position q of layer m - 1, the first layer's parents fixed), and the quads to the strands'
// fixed tips form, on the top layer's rows, the same Laplacian L0 again (no quad joins a tip's
// hair direction to a free vertex's). In hair-direction variables A is then (I + 1 1^T) (x) L0
// over the K layers, whose inverse is (I - 1 1^T / (K + 1)) (x) L0^-1: the layer solves
// followed by subtracting 1 / (K + 1) of their sum along each strand. The preconditioner is
// then A^-1 (to rounding) and CG converges in one iteration. Otherwise (layers of
// different topology, strands of different lengths, pins inside strands) the same idea is used
// strand by strand, symmetrically: M^-1 = D^-1 P^1/2 L^-1 P^1/2 D^-T, where P^1/2 subtracts
// c_s = (1 - 1/sqrt(K_s + 1)) / K_s of each strand's sum from its K_s values ((I - c 1 1^T)^2 =
// (I + 1 1^T)^-1), over every strand that is a plain chain from a fixed parent to a fixed
// vertex. Still SPD; not exact, but 1.5 to 2x fewer iterations than M = D^T L D there.
#pragma once

#include "core/mesh_data.hpp"

#include <cstdint>
#include <vector>

namespace hairmesh {
namespace internal {

struct SolveSystem;

// Scalar of the layer solves and their right-hand sides.
using LayerReal = double;


// Nested dissection order (level-structure separators) of a graph given as CSR adjacency
// without the diagonal: order[new] = old. Deterministic.
std::vector<int32_t> nestedDissection(int32_t n, const std::vector<int64_t>& ptr,
                                      const std::vector<int32_t>& adj);

// Up-looking sparse Cholesky A = L L^T, L stored by columns with the diagonal first. Factorised
// and solved in double on many right-hand sides at once (SIMD across them). (In float, the
// solves left a relative error of about 1e-5, so an exact preconditioner still needed two
// iterations to reach 1e-8; in double it needs one, for 10 % more time a solve.)
struct SparseCholesky {
    int32_t n = 0;
    std::vector<int64_t> colPtr;
    std::vector<int32_t> rowIdx;
    std::vector<LayerReal> vals;  // L, the diagonal replaced by its reciprocal
    // The same strictly lower entries by rows (forward substitution gathers a row). Right-hand
    // sides are stored in factor order.
    std::vector<int64_t> rowPtrR;
    std::vector<int32_t> colIdxR;
    std::vector<LayerReal> valsR;

    // Above this many non-zeros (24 bytes each once the row copy is built: 2.4 GB) factor()
    // refuses, and the solver falls back to the strand preconditioner instead of exhausting
    // memory.
    static constexpr int64_t kMaxNonZeros = 100'000'000;

    // A symmetric, both triangles, CSR (any column order within a row). Returns false when A is
    // not positive definite or its factor would exceed kMaxNonZeros (the factor is then unusable).
    bool factor(int32_t n, const std::vector<int64_t>& ptr, const std::vector<int32_t>& cols,
                const std::vector<double>& values);
    // After factor(): the row copy.
    void buildRows();
    // After buildRows(): the parallel plan. Disjoint subtrees of the elimination tree (the
    // pieces nested dissection cut apart) are independent in both substitutions, each solved
    // for all columns by one task; the other rows (the separators above them) come after them
    // forward and before them backward, split by columns.
    void planTasks();
    std::vector<int64_t> taskPtr;   // task t: taskRows[taskPtr[t] .. taskPtr[t + 1]), ascending
    std::vector<int32_t> taskRows;
    std::vector<int32_t> upper;     // ascending

    // Y = (L L^T)^-1 Y for all W columns (a multiple of 8) of the n rows. Each row's sums are
    // the same whatever the threads; AVX2 where the CPU has it, SSE2 otherwise, with the same
    // operations in the same order (no fused multiply-add), so the results are bitwise the same.
    void solve(LayerReal* Y, std::size_t W) const;
};

struct LayerPreconditioner {
    // Layers whose Laplacians are identical (same free rows in the same relative order, same
    // entries) share one factor and are solved together as extra right-hand sides.
    struct Group {
        SparseCholesky chol;
        std::vector<std::vector<int32_t>> rows;  // per member layer: factor position -> system row
    };
    std::vector<Group> groups;
    // The right-hand sides of all groups, for C = 1 or 3 columns a row: group g's rows
    // are its factor positions (the order of the substitutions), each holding its members' C values
    // side by side, padded to a multiple of 8 (width[C][g]). System row i's C values sit at
    // slot[C][i].
    std::vector<std::size_t> base[4], width[4];
    std::vector<int64_t> slot[4];
    std::size_t total[4] = {0, 0, 0, 0};

    // The strands that are plain chains (chain s: rows chainRows[chainPtr[s] .. chainPtr[s + 1]),
    // bottom up) and their tip-term coefficients: c_s = 1 / (K + 1) on a uniform stack
    // (exactStack: P, applied after the layer solves), (1 - 1/sqrt(K + 1)) / K otherwise
    // (P^1/2, applied before and after).
    bool exactStack = false;
    std::vector<int64_t> chainPtr{0};
    std::vector<int32_t> chainRows;
    std::vector<LayerReal> chainScale;
    // y -= c_s * (sum of y over the chain), for every chain and coordinate.
    void strandTerm(LayerReal* Y, int C) const;

    std::size_t scratchSize(int C) const { return total[C]; }  // values of Y
    // Y = L^-1 Y in place (slots as above), C = 1 or 3. Padding columns are zeroed first.
    void solve(LayerReal* Y, int C) const;
};

// Build it for the system's free rows. Returns false (out untouched) when a layer Laplacian is
// not positive definite, which the under-constrained checks of assemble() rule out.
bool buildLayerPreconditioner(const MeshData& m, const SolveSystem& s, LayerPreconditioner& out);

} // namespace internal
} // namespace hairmesh
