#pragma once

// Helpers for the tests of unstructured meshes (importers' UnstructuredMesh): comparing two
// meshes whole, and reading through the reader process for one test.

#include <string>

#include "bauvox/importers/UnstructuredMesh.hpp"

namespace bauvox::test {

/// Expects @p actual to equal @p expected in everything: points, shapes, cell and polyhedron face
/// ids, times, skipped cells and every field (name, location, components, each step's values bit
/// for bit, NaN included). @p context goes into every failure message.
void expectSameMesh(const importers::UnstructuredMesh& actual, const importers::UnstructuredMesh& expected, const std::string& context = {});

/// Sends reads to the bauvox executable's reader process (BAUVOX_BINARY) for one scope; with
/// @p trusted only the VTK part of a mesh read goes there (the job "unstructured-mesh").
class ThroughTheReaderProcess {
public:
    explicit ThroughTheReaderProcess(bool trusted = false);
    ~ThroughTheReaderProcess();
    ThroughTheReaderProcess(const ThroughTheReaderProcess&) = delete;
    ThroughTheReaderProcess& operator=(const ThroughTheReaderProcess&) = delete;
};

}  // namespace bauvox::test
