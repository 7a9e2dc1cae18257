// SPDX-License-Identifier: Apache-2.0
#include "cli/cli.hpp"

#include <glm/common.hpp>

#include <chrono>

using namespace hairmesh;
using namespace hairmesh::cli;

namespace {

int cmdValidate(int argc, char** argv)
{
    Args a = parse(argc, argv, 2, {}, {});
    if (a.has("help")) {
        std::printf("usage: hairmesh validate MESH\n  Lists every violation of the paper's "
                    "constraints; exit status 1 if any.\n");
        return 0;
    }
    checkPositionals(a.positional, "validate");
    if (a.positional.size() != 1) throw Usage("validate needs one MESH");
    // The loaders validate and refuse an invalid mesh with its violations listed.
    std::vector<std::string> errs;
    try {
        HairMesh m = openMesh(a.positional[0]);
        errs = m.validate();
    } catch (const Error& e) {
        if (e.code() != ErrorCode::InvalidMesh && e.code() != ErrorCode::Parse) throw;
        errs.push_back(e.what());
    }
    for (auto& e : errs) std::printf("%s\n", e.c_str());
    if (errs.empty()) std::printf("%s: valid\n", a.positional[0].c_str());
    return errs.empty() ? 0 : 1;
}

Command registration("validate",
                     "list every violation of the hair-mesh constraints (exit 1 if any)",
                     cmdValidate);

} // namespace
