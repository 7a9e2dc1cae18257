// SPDX-License-Identifier: Apache-2.0
// The solve module (paper 3.3): placing the internal vertices, its results and its system.
#include "bindings.hpp"

#include <hairmesh/solve.hpp>

#include <sstream>

namespace hairmesh {
namespace python {

namespace {

using MeshClass = py::class_<PyMesh>;

SolveOptions solveOptions(double tolerance, int maxIterations, const py::object& pins,
                          bool warmStart, const std::string& preconditioner,
                          const std::string& underConstrained, const std::string& axes)
{
    SolveOptions o;
    o.tolerance = tolerance;
    o.maxIterations = maxIterations;
    if (!pins.is_none()) o.pins = toIndexList(pins, "pins");
    o.warmStart = warmStart;
    if (preconditioner == "jacobi")
        o.preconditioner = Preconditioner::Jacobi;
    else if (preconditioner == "none")
        o.preconditioner = Preconditioner::None;
    else if (preconditioner == "strand")
        o.preconditioner = Preconditioner::Strand;
    else if (preconditioner == "layers")
        o.preconditioner = Preconditioner::Layers;
    else
        throw py::value_error(
            "preconditioner must be 'layers', 'jacobi', 'strand' or 'none', not '" +
            preconditioner + "'");
    if (underConstrained == "fail")
        o.underConstrained = UnderConstrainedRule::Fail;
    else if (underConstrained == "anchor-lowest")
        o.underConstrained = UnderConstrainedRule::AnchorLowest;
    else
        throw py::value_error("under_constrained must be 'fail' or 'anchor-lowest', not '" +
                              underConstrained + "'");
    o.axes = 0;
    for (char c : axes) {
        if (c == 'x')
            o.axes |= AxisX;
        else if (c == 'y')
            o.axes |= AxisY;
        else if (c == 'z')
            o.axes |= AxisZ;
        else
            throw py::value_error("axes must be letters of 'xyz', not '" + axes + "'");
    }
    return o;
}

const char* kSolveArgsDoc =
    "tolerance: stop when ||b - A x|| <= tolerance * ||b|| for every solved coordinate; "
    "max_iterations: cap (reaching it is no error: success is False); pins: extra fixed vertex "
    "ids; warm_start: start from the current positions (False: a cold start); preconditioner "
    "'layers' (default: exact layer Laplacian solves in hair-direction variables, 1 to a few "
    "iterations) | 'jacobi' | 'strand' (D^T W D, diagonal W; docs/solver.md) | 'none'; "
    "under_constrained 'fail' (InvalidOperationError naming the vertices) | 'anchor-lowest' "
    "(pin the lowest vertex of each free component nothing fixes); axes: which of 'xyz' to solve; "
    "progress(f) once per iteration, False cancels (positions untouched). The GIL is released.";

// SolveState and SolveResult: what a solve reports.
void exportSolveResults(py::module_& m)
{
    py::class_<SolveState>(m, "SolveState",
                           "Outcome of an iterative solve (after OpenVDB's math::pcg::State).")
        .def_readonly("success", &SolveState::success,
                      "Every solved coordinate reached the tolerance.")
        .def_readonly("iterations", &SolveState::iterations,
                      "PCG iterations (the coordinates run in lockstep).")
        .def_readonly("relative_error", &SolveState::relativeError,
                      "Max over coordinates of ||b - A x|| / ||b||.")
        .def_readonly("absolute_error", &SolveState::absoluteError,
                      "Max over coordinates of ||b - A x|| (mesh units).")
        .def(
            "__bool__", [](const SolveState& s) { return s.success; },
            "True when the solve converged.")
        .def("__repr__", [](const SolveState& s) {
            std::ostringstream o;
            o << "<hairmesh.SolveState: " << (s.success ? "converged" : "not converged") << " in "
              << s.iterations << " iterations, relative error " << s.relativeError << ">";
            return o.str();
        });
    py::class_<SolveResult>(m, "SolveResult",
                            "What HairMesh.solve() did: the solver state and the system's size.")
        .def_readonly("state", &SolveResult::state, "The SolveState.")
        .def_property_readonly(
            "success", [](const SolveResult& r) { return r.state.success; }, "state.success.")
        .def_property_readonly(
            "iterations", [](const SolveResult& r) { return r.state.iterations; },
            "state.iterations.")
        .def_property_readonly(
            "relative_error", [](const SolveResult& r) { return r.state.relativeError; },
            "state.relative_error.")
        .def_property_readonly(
            "absolute_error", [](const SolveResult& r) { return r.state.absoluteError; },
            "state.absolute_error.")
        .def_readonly("free_vertices", &SolveResult::freeVertices, "Number of vertices solved for.")
        .def_readonly("fixed_vertices", &SolveResult::fixedVertices,
                      "Number of vertices held fixed.")
        .def_property_readonly(
            "anchored",
            [](const SolveResult& r) { return copyArray(r.anchored.data(), r.anchored.size()); },
            "Vertices pinned by under_constrained='anchor-lowest' (int32 array).")
        .def_readonly("reused_system", &SolveResult::reusedSystem,
                      "The assembled system came from the cache.")
        .def_readonly("assemble_seconds", &SolveResult::assembleSeconds,
                      "Time spent assembling the system.")
        .def_readonly("solve_seconds", &SolveResult::solveSeconds,
                      "Time spent in the right-hand side, PCG and write-back.")
        .def(
            "__bool__", [](const SolveResult& r) { return r.state.success; },
            "True when the solve converged.")
        .def("__repr__", [](const SolveResult& r) {
            std::ostringstream o;
            o << "<hairmesh.SolveResult: " << (r.state.success ? "converged" : "not converged")
              << " in " << r.state.iterations << " iterations, " << r.freeVertices
              << " free vertices>";
            return o.str();
        });
}

// HairMesh.solve and HairMesh.move_external: the solver on the mesh, positions views attached.
void defineSolves(MeshClass& mesh)
{
    mesh.def(
            "solve",
            [](PyMesh& s, double tolerance, int maxIterations, py::object pins, bool warmStart,
               const std::string& preconditioner, const std::string& underConstrained,
               const std::string& axes, py::object progress) {
                WriteGuard g(s.busy, "HairMesh.solve");
                SolveOptions o = solveOptions(tolerance, maxIterations, pins, warmStart,
                                              preconditioner, underConstrained, axes);
                Progress p(progress);
                o.progress = p.fn();
                return editMesh(
                    s, [&] { return withoutGil(p, [&] { return relaxInternal(s.mesh, o); }); });
            },
            py::kw_only(), py::arg("tolerance") = 1e-8, py::arg("max_iterations") = 5000,
            py::arg("pins") = py::none(), py::arg("warm_start") = true,
            py::arg("preconditioner") = "layers", py::arg("under_constrained") = "fail",
            py::arg("axes") = "xyz", py::arg("progress") = py::none(),
            (std::string("Place the internal vertices (paper 3.3): minimise the difference of "
                         "hair directions along every side quad with the root layer, the external "
                         "vertices and the pins fixed, by preconditioned CG (default: the exact "
                         "layers preconditioner). Positions views stay attached and show the "
                         "result. Returns a SolveResult. ") +
             kSolveArgsDoc)
                .c_str())
        .def(
            "move_external",
            [](PyMesh& s, py::object ids, py::object positions, double tolerance, int maxIterations,
               py::object pins, bool warmStart, const std::string& preconditioner,
               const std::string& underConstrained, const std::string& axes, py::object progress) {
                WriteGuard g(s.busy, "HairMesh.move_external");
                auto v = toIndexList(ids, "ids");
                auto p3 = toVec3List(positions, "positions");
                SolveOptions o = solveOptions(tolerance, maxIterations, pins, warmStart,
                                              preconditioner, underConstrained, axes);
                Progress p(progress);
                o.progress = p.fn();
                return editMesh(s, [&] {
                    return withoutGil(p, [&] {
                        return moveExternalVertices(s.mesh, {v.data(), v.size()},
                                                    {p3.data(), p3.size()}, o);
                    });
                });
            },
            py::arg("ids"), py::arg("positions"), py::kw_only(), py::arg("tolerance") = 1e-8,
            py::arg("max_iterations") = 5000, py::arg("pins") = py::none(),
            py::arg("warm_start") = true, py::arg("preconditioner") = "layers",
            py::arg("under_constrained") = "fail", py::arg("axes") = "xyz",
            py::arg("progress") = py::none(),
            (std::string("Move fixed vertices (root, external or pinned) to positions (n, 3), then "
                         "solve; on error nothing moves. Returns a SolveResult. ") +
             kSolveArgsDoc)
                .c_str());
}

// The system solve() works on, as arrays (copies).
py::dict internalSystemDict(PyMesh& s, py::object pins, const std::string& underConstrained)
{
    ReadGuard g(s.busy, "HairMesh.internal_system");
    SolveOptions o = solveOptions(1e-8, 1, pins, true, "jacobi", underConstrained, "xyz");
    InternalSystem sys;
    {
        py::gil_scoped_release release;
        sys = internalSystem(s.mesh, o);
    }
    py::dict d;
    d["free_vertices"] = copyArray(sys.freeVertices.data(), sys.freeVertices.size());
    d["row_offsets"] = copyArray(sys.rowOffsets.data(), sys.rowOffsets.size());
    d["columns"] = copyArray(sys.columns.data(), sys.columns.size());
    d["values"] = copyArray(sys.values.data(), sys.values.size());
    auto vec3 = [](const std::vector<Vec3>& v) {
        py::array_t<double> a({py::ssize_t(v.size()), py::ssize_t(3)});
        if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(Vec3));
        return a;
    };
    d["rhs"] = vec3(sys.rhs);
    d["start"] = vec3(sys.start);
    d["origin"] = py::make_tuple(sys.origin.x, sys.origin.y, sys.origin.z);
    return d;
}

} // namespace

void exportSolve(py::module_& m)
{
    exportSolveResults(m);
    MeshClass mesh = m.attr("HairMesh");
    defineSolves(mesh);
    mesh.def("internal_system", &internalSystemDict, py::kw_only(), py::arg("pins") = py::none(),
             py::arg("under_constrained") = "fail",
             "The SPD system A x = b solve() works on, as a dict of arrays: free_vertices (row i "
             "is that vertex), CSR row_offsets/columns/values of A, rhs b (n, 3), start (n, 3) and "
             "origin (solution position = origin + x). For checks with an external solver (e.g. "
             "scipy).");
    m.def("release_solver_cache", &releaseSolverCache, "Free the solver's cached systems.");
}

} // namespace python
} // namespace hairmesh
