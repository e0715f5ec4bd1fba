#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "bauvox/core/Error.hpp"
#include "bauvox/samples/Samples.hpp"

namespace bauvox::samples {

namespace fs = std::filesystem;

namespace {

void writeAtomically(const fs::path& file, const std::string& text) {
    fs::path temporary = file;
    temporary += ".part";
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw FileError(file, "cannot open for writing");
        out << text;
        if (!out.flush()) {
            out.close();
            fs::remove(temporary);
            throw FileError(file, "write failed");
        }
    }
    std::error_code ec;
    fs::rename(temporary, file, ec);
    if (ec) throw FileError(file, "cannot move the written file into place: " + ec.message());
}

/// OBJ/MTL names may not contain white space.
std::string objName(const std::string& name) {
    std::string out = name;
    for (char& c : out) {
        if (c == ' ' || c == '\t') c = '_';
    }
    return out;
}

std::string number(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", v);
    return buffer;
}

}  // namespace

void writeObj(const Mesh& mesh, const fs::path& objFile) {
    mesh.validate();
    fs::path mtlFile = objFile;
    mtlFile.replace_extension(".mtl");

    std::ostringstream mtl;
    mtl << "# bauvox sample materials\n";
    for (const MeshPart& part : mesh.parts) {
        mtl << "newmtl " << objName(part.name) << "\n"
            << "Kd " << number(part.colour.r) << ' ' << number(part.colour.g) << ' ' << number(part.colour.b) << "\n"
            << "d " << number(part.colour.a) << "\n\n";
    }

    std::ostringstream obj;
    obj << "# bauvox sample model, building coordinates (metres, Z up)\n"
        << "mtllib " << mtlFile.filename().string() << "\n";
    for (const glm::vec3& p : mesh.positions) obj << "v " << number(p.x) << ' ' << number(p.y) << ' ' << number(p.z) << "\n";
    for (const glm::vec3& n : mesh.normals) obj << "vn " << number(n.x) << ' ' << number(n.y) << ' ' << number(n.z) << "\n";
    for (const MeshPart& part : mesh.parts) {
        obj << "o " << objName(part.name) << "\nusemtl " << objName(part.name) << "\n";
        for (std::uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; i += 3) {
            obj << 'f';
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t v = mesh.indices[i + static_cast<std::uint32_t>(k)] + 1;  // OBJ counts from 1
                obj << ' ' << v << "//" << v;
            }
            obj << "\n";
        }
    }
    writeAtomically(mtlFile, mtl.str());
    writeAtomically(objFile, obj.str());
}

}  // namespace bauvox::samples
