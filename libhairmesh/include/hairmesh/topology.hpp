// Topological operations of paper section 3.2 beyond Face Extrude (which is on HairMesh).
// Every operation keeps the mesh valid or throws Error and changes nothing (transactional),
// and returns the old-to-new index maps so hosts keep their selections across edits.
#pragma once

#include <hairmesh/mesh.hpp>

#include <vector>

namespace hairmesh {

struct EditResult {
    std::vector<int32_t> vertexMap;  // old vertex id -> new id, -1 when removed
    std::vector<int32_t> faceMap;    // old face id -> new id, -1 when removed
    std::vector<int32_t> newVertices;
    std::vector<int32_t> newFaces;
    uint64_t topologyRevision = 0;   // the mesh's revision after the edit
};

} // namespace hairmesh
