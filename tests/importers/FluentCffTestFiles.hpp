#pragma once

// Writes small 3-D ANSYS Fluent CFF case and data files with the HDF5 C API, in Fluent's layout
// (as the 2-D room sample and VTK's vtkFLUENTCFFReader read it): /meshes/1 with its counts,
// nodes/coords/<k> (n x 3), faces/nodes/<k>/{nnodes,nodes}, faces/c0|c1/<k>, cells/ctype/<k>,
// and /results/1/phase-1/cells/<field>/1 in the data file. Shared by the reader's tests and the
// bad-file corpus.

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace bauvox::test::fluent {

/// Fluent's cell types (elementType / cell-types).
enum CellType : int { Tetra = 2, Hexahedron = 4, Pyramid = 5, Wedge = 6, Polyhedron = 7 };

/// A 3-D case as Fluent stores it: faces shared by the cells on both sides.
struct Case {
    std::vector<glm::dvec3> nodes;
    std::vector<std::vector<std::uint64_t>> faces;  ///< 1-based node ids, right-hand normal out of c0
    std::vector<std::uint64_t> c0, c1;              ///< 1-based cells; c1 0 at the boundary
    std::vector<int> cellTypes;                     ///< per cell
    std::vector<glm::dvec3> centroids;              ///< per cell (the mean of its nodes)
    /// Faces are written in this many sections (split evenly).
    int faceSections = 1;
    /// Cell zones (/meshes/1/cells/zoneTopology); none: the group is not written.
    struct Zone {
        std::string name;
        int id = 0;
        std::uint64_t minId = 0, maxId = 0;
    };
    std::vector<Zone> zones;
};

/// Builds the shared faces of cells given as faces of 0-based node ids (any orientation; the
/// cells must be convex so their centroid orients the faces).
class CaseBuilder {
public:
    std::uint64_t node(const glm::dvec3& p) {
        c_.nodes.push_back(p);
        return c_.nodes.size() - 1;
    }
    void cell(int type, const std::vector<std::vector<std::uint64_t>>& faces) {
        const std::uint64_t id = c_.cellTypes.size() + 1;
        c_.cellTypes.push_back(type);
        std::vector<std::uint64_t> all;
        for (const auto& f : faces) all.insert(all.end(), f.begin(), f.end());
        std::sort(all.begin(), all.end());
        all.erase(std::unique(all.begin(), all.end()), all.end());
        glm::dvec3 centre(0.0);
        for (const std::uint64_t n : all) centre += c_.nodes[n] / static_cast<double>(all.size());
        c_.centroids.push_back(centre);
        for (std::vector<std::uint64_t> f : faces) {
            std::vector<std::uint64_t> key = f;
            std::sort(key.begin(), key.end());
            if (const auto it = known_.find(key); it != known_.end()) {
                c_.c1[it->second] = id;
                continue;
            }
            glm::dvec3 normal(0.0), mid(0.0);
            for (std::size_t i = 0; i < f.size(); ++i) {
                normal += glm::cross(c_.nodes[f[i]], c_.nodes[f[(i + 1) % f.size()]]);
                mid += c_.nodes[f[i]] / static_cast<double>(f.size());
            }
            if (glm::dot(normal, mid - centre) < 0) std::reverse(f.begin(), f.end());
            for (std::uint64_t& n : f) ++n;
            known_[key] = c_.faces.size();
            c_.faces.push_back(f);
            c_.c0.push_back(id);
            c_.c1.push_back(0);
        }
    }
    /// The case, interior faces first (as Fluent orders its face zones: one c1 section for them).
    Case take() {
        std::vector<std::size_t> order(c_.faces.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::stable_partition(order.begin(), order.end(), [&](std::size_t f) { return c_.c1[f] != 0; });
        Case out = std::move(c_);
        std::vector<std::vector<std::uint64_t>> faces;
        std::vector<std::uint64_t> c0, c1;
        for (const std::size_t f : order) {
            faces.push_back(std::move(out.faces[f]));
            c0.push_back(out.c0[f]);
            c1.push_back(out.c1[f]);
        }
        out.faces = std::move(faces);
        out.c0 = std::move(c0);
        out.c1 = std::move(c1);
        return out;
    }

private:
    Case c_;
    std::map<std::vector<std::uint64_t>, std::size_t> known_;
};

/// The six faces of a hexahedron with corners in VTK order.
inline std::vector<std::vector<std::uint64_t>> hexFaces(const std::array<std::uint64_t, 8>& v) {
    return {{v[0], v[1], v[2], v[3]}, {v[4], v[5], v[6], v[7]}, {v[0], v[1], v[5], v[4]},
            {v[1], v[2], v[6], v[5]}, {v[2], v[3], v[7], v[6]}, {v[3], v[0], v[4], v[7]}};
}

/// How boxCase fills each cube.
enum class BoxCells {
    Hexahedra,
    /// The six tetrahedra of its Kuhn subdivision (conformal across cubes; the tetrahedron holding
    /// a point is set by the order of its coordinates inside the cube, the largest first).
    Tetrahedra,
    /// Two wedges split by the vertical plane x = y of the cube (x > y: the first).
    Wedges,
};

/// nx x ny x nz cubes of edge @p h from the origin, filled with @p cells.
inline Case boxCase(int nx, int ny, int nz, double h, BoxCells cells) {
    CaseBuilder b;
    const auto id = [&](int i, int j, int k) { return static_cast<std::uint64_t>(i + (nx + 1) * (j + (ny + 1) * k)); };
    for (int k = 0; k <= nz; ++k)
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i) b.node(glm::dvec3(i, j, k) * h);
    for (int k = 0; k < nz; ++k) {
        for (int j = 0; j < ny; ++j) {
            for (int i = 0; i < nx; ++i) {
                const std::array<std::uint64_t, 8> v{id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
                                                     id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
                if (cells == BoxCells::Hexahedra) {
                    b.cell(Hexahedron, hexFaces(v));
                    continue;
                }
                if (cells == BoxCells::Wedges) {
                    // Triangles (0, 1, 2) and (0, 2, 3) of the bottom square, extruded.
                    for (const auto& t : {std::array<std::size_t, 3>{0, 1, 2}, std::array<std::size_t, 3>{0, 2, 3}}) {
                        const std::uint64_t a = v[t[0]], bb = v[t[1]], c = v[t[2]], d = v[t[0] + 4], e = v[t[1] + 4], f = v[t[2] + 4];
                        b.cell(Wedge, {{a, bb, c}, {d, e, f}, {a, bb, e, d}, {bb, c, f, e}, {c, a, d, f}});
                    }
                    continue;
                }
                const std::array<std::array<int, 3>, 6> orders{{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
                for (const auto& order : orders) {
                    std::array<int, 3> at{i, j, k};
                    std::array<std::uint64_t, 4> corners{};
                    corners[0] = id(at[0], at[1], at[2]);
                    for (int s = 0; s < 3; ++s) {
                        ++at[static_cast<std::size_t>(order[static_cast<std::size_t>(s)])];
                        corners[static_cast<std::size_t>(s + 1)] = id(at[0], at[1], at[2]);
                    }
                    b.cell(Tetra, {{corners[0], corners[1], corners[2]}, {corners[0], corners[1], corners[3]}, {corners[0], corners[2], corners[3]}, {corners[1], corners[2], corners[3]}});
                }
            }
        }
    }
    return b.take();
}

/// Four cells of four kinds: the unit cube (a hexahedron), a pyramid on its top (apex at z = 1.5),
/// a pentagonal prism beside it at x = 1..2.5 (a polyhedron of quads and two pentagons) and a
/// tetrahedron touching the prism along its far edge only. Faces mix triangles, quadrilaterals and
/// pentagons.
inline Case mixedCase() {
    CaseBuilder b;
    std::array<std::uint64_t, 8> cube{};
    const glm::dvec3 corners[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    for (int i = 0; i < 8; ++i) cube[static_cast<std::size_t>(i)] = b.node(corners[i]);
    b.cell(Hexahedron, hexFaces(cube));
    const std::uint64_t apex = b.node({0.5, 0.5, 1.5});
    b.cell(Pyramid, {{cube[4], cube[5], cube[6], cube[7]}, {cube[4], cube[5], apex}, {cube[5], cube[6], apex}, {cube[6], cube[7], apex}, {cube[7], cube[4], apex}});
    // The pentagon (1,0) (2,0) (2.5,0.5) (2,1) (1,1), extruded from z = 0 to 1; it shares the cube's x = 1 face.
    const std::uint64_t p0 = cube[1], p4 = cube[2], q0 = cube[5], q4 = cube[6];
    const std::uint64_t p1 = b.node({2, 0, 0}), p2 = b.node({2.5, 0.5, 0}), p3 = b.node({2, 1, 0});
    const std::uint64_t q1 = b.node({2, 0, 1}), q2 = b.node({2.5, 0.5, 1}), q3 = b.node({2, 1, 1});
    b.cell(Polyhedron, {{p0, p1, p2, p3, p4}, {q0, q1, q2, q3, q4}, {p0, p1, q1, q0}, {p1, p2, q2, q1}, {p2, p3, q3, q2}, {p3, p4, q4, q3}, {p4, p0, q0, q4}});
    // The tetrahedron shares only the edge p2-q2 with the prism (no face): conformal.
    const std::uint64_t t = b.node({3.0, 0.5, 0.5});
    const std::uint64_t u = b.node({3.0, 1.0, 1.0});
    b.cell(Tetra, {{p2, q2, t}, {p2, q2, u}, {p2, t, u}, {q2, t, u}});
    return b.take();
}

namespace detail {

inline hid_t intermediate() {
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    return lcpl;
}

inline void attribute(hid_t object, const char* name, hid_t type, const void* value) {
    const hsize_t one = 1;
    const hid_t space = H5Screate_simple(1, &one, nullptr);
    const hid_t a = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, value);
    H5Aclose(a);
    H5Sclose(space);
}

inline void idRange(hid_t object, std::uint64_t minId, std::uint64_t maxId) {
    attribute(object, "minId", H5T_NATIVE_UINT64, &minId);
    attribute(object, "maxId", H5T_NATIVE_UINT64, &maxId);
}

inline void group(hid_t file, const std::string& path) {
    const hid_t lcpl = intermediate();
    H5Gclose(H5Gcreate2(file, path.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT));
    H5Pclose(lcpl);
}

inline void sectionCount(hid_t file, const std::string& path, std::uint64_t n) {
    const hid_t g = H5Oopen(file, path.c_str(), H5P_DEFAULT);
    attribute(g, "nSections", H5T_NATIVE_UINT64, &n);
    H5Oclose(g);
}

/// Dataset @p path of @p fileType from @p values (memType), of shape @p dims; minId/maxId when given.
template <class T>
void dataset(hid_t file, const std::string& path, hid_t fileType, hid_t memType, const std::vector<T>& values, std::vector<hsize_t> dims,
             std::uint64_t minId = 0, std::uint64_t maxId = 0) {
    const hid_t lcpl = intermediate();
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t d = H5Dcreate2(file, path.c_str(), fileType, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    if (d < 0) throw std::runtime_error("cannot create " + path);
    if (!values.empty()) H5Dwrite(d, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    if (minId != 0) idRange(d, minId, maxId);
    H5Dclose(d);
    H5Sclose(space);
    H5Pclose(lcpl);
}

inline void text(hid_t file, const std::string& path, const std::string& value) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size() + 1);
    H5Tset_strpad(type, H5T_STR_NULLTERM);
    std::vector<char> bytes(value.begin(), value.end());
    bytes.push_back('\0');
    dataset(file, path, type, type, bytes, {1});
    H5Tclose(type);
}

}  // namespace detail

/// A cell field: components per cell and cells * components values, of phase 1, 2, ...
struct Field {
    std::string name;
    int components = 1;
    std::vector<double> values;
    int phase = 1;
};

inline const std::string kOrigin = "ANSYS_FLUENT 20.2 Build 10176 (written by bauvox's tests)";

/// Writes @p c as `<stem>.cas.h5` in @p folder.
inline void writeCase(const Case& c, const std::filesystem::path& folder, const std::string& stem) {
    using namespace detail;
    const std::string& origin = kOrigin;
    const std::uint64_t nodes = c.nodes.size(), faces = c.faces.size(), cells = c.cellTypes.size();
    {
        const hid_t f = H5Fcreate((folder / (stem + ".cas.h5")).c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        text(f, "/settings/Origin", origin);
        group(f, "/meshes/1");
        const hid_t mesh = H5Gopen2(f, "/meshes/1", H5P_DEFAULT);
        const std::int32_t dimension = 3;
        const std::uint64_t zero = 0;
        attribute(mesh, "dimension", H5T_NATIVE_INT32, &dimension);
        attribute(mesh, "nodeCount", H5T_NATIVE_UINT64, &nodes);
        attribute(mesh, "faceCount", H5T_NATIVE_UINT64, &faces);
        attribute(mesh, "cellCount", H5T_NATIVE_UINT64, &cells);
        for (const char* offset : {"nodeOffset", "faceOffset", "cellOffset"}) attribute(mesh, offset, H5T_NATIVE_UINT64, &zero);
        H5Gclose(mesh);

        std::vector<double> xyz;
        for (const glm::dvec3& p : c.nodes) xyz.insert(xyz.end(), {p.x, p.y, p.z});
        dataset(f, "/meshes/1/nodes/coords/1", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, xyz, {nodes, 3}, 1, nodes);

        const std::uint64_t per = (faces + static_cast<std::uint64_t>(c.faceSections) - 1) / static_cast<std::uint64_t>(c.faceSections);
        std::uint64_t written = 0;
        for (std::uint64_t from = 0, k = 1; from < faces; from += per, ++k) {
            const std::uint64_t to = std::min(faces, from + per);
            const std::string g = "/meshes/1/faces/nodes/" + std::to_string(k);
            group(f, g);
            const hid_t section = H5Gopen2(f, g.c_str(), H5P_DEFAULT);
            idRange(section, from + 1, to);
            H5Gclose(section);
            std::vector<std::int16_t> nnodes;
            std::vector<std::uint32_t> ids;
            for (std::uint64_t i = from; i < to; ++i) {
                nnodes.push_back(static_cast<std::int16_t>(c.faces[i].size()));
                for (const std::uint64_t n : c.faces[i]) ids.push_back(static_cast<std::uint32_t>(n));
            }
            dataset(f, g + "/nnodes", H5T_STD_I16LE, H5T_NATIVE_INT16, nnodes, {nnodes.size()});
            dataset(f, g + "/nodes", H5T_STD_U32LE, H5T_NATIVE_UINT32, ids, {ids.size()});
            written = k;
        }
        sectionCount(f, "/meshes/1/faces/nodes", written);

        std::vector<std::uint32_t> c0(c.c0.begin(), c.c0.end());
        dataset(f, "/meshes/1/faces/c0/1", H5T_STD_U32LE, H5T_NATIVE_UINT32, c0, {faces}, 1, faces);
        sectionCount(f, "/meshes/1/faces/c0", 1);
        // c1: a section per run of interior faces (boundary faces have none).
        std::uint64_t runs = 0;
        for (std::uint64_t i = 0; i < faces;) {
            if (c.c1[i] == 0) {
                ++i;
                continue;
            }
            std::uint64_t j = i;
            std::vector<std::uint32_t> run;
            while (j < faces && c.c1[j] != 0) run.push_back(static_cast<std::uint32_t>(c.c1[j++]));
            dataset(f, "/meshes/1/faces/c1/" + std::to_string(++runs), H5T_STD_U32LE, H5T_NATIVE_UINT32, run, {run.size()}, i + 1, j);
            i = j;
        }
        if (runs == 0) group(f, "/meshes/1/faces/c1");
        sectionCount(f, "/meshes/1/faces/c1", runs);

        group(f, "/meshes/1/cells/ctype/1");
        const hid_t ctype = H5Gopen2(f, "/meshes/1/cells/ctype/1", H5P_DEFAULT);
        idRange(ctype, 1, cells);
        const bool mixed = std::any_of(c.cellTypes.begin(), c.cellTypes.end(), [&](int t) { return t != c.cellTypes.front(); });
        const std::int16_t elementType = static_cast<std::int16_t>(mixed ? 0 : c.cellTypes.front());
        attribute(ctype, "elementType", H5T_NATIVE_INT16, &elementType);
        H5Gclose(ctype);
        if (mixed) {
            std::vector<std::int16_t> types(c.cellTypes.begin(), c.cellTypes.end());
            dataset(f, "/meshes/1/cells/ctype/1/cell-types", H5T_STD_I16LE, H5T_NATIVE_INT16, types, {cells});
        }
        sectionCount(f, "/meshes/1/cells/ctype", 1);
        if (!c.zones.empty()) {
            // Fluent's layout (as the 2-D room writes it): one entry per zone, the names joined by ';'.
            group(f, "/meshes/1/cells/zoneTopology");
            const hid_t zt = H5Gopen2(f, "/meshes/1/cells/zoneTopology", H5P_DEFAULT);
            const std::uint64_t nZones = c.zones.size();
            attribute(zt, "nZones", H5T_NATIVE_UINT64, &nZones);
            H5Gclose(zt);
            std::vector<std::int32_t> ids, dims;
            std::vector<std::uint64_t> mins, maxs;
            std::string names;
            for (const Case::Zone& z : c.zones) {
                ids.push_back(z.id);
                dims.push_back(3);
                mins.push_back(z.minId);
                maxs.push_back(z.maxId);
                names += (names.empty() ? "" : ";") + z.name;
            }
            dataset(f, "/meshes/1/cells/zoneTopology/id", H5T_STD_I32LE, H5T_NATIVE_INT32, ids, {nZones});
            dataset(f, "/meshes/1/cells/zoneTopology/dimension", H5T_STD_I32LE, H5T_NATIVE_INT32, dims, {nZones});
            dataset(f, "/meshes/1/cells/zoneTopology/minId", H5T_STD_U64LE, H5T_NATIVE_UINT64, mins, {nZones});
            dataset(f, "/meshes/1/cells/zoneTopology/maxId", H5T_STD_U64LE, H5T_NATIVE_UINT64, maxs, {nZones});
            text(f, "/meshes/1/cells/zoneTopology/name", names);
        }
        H5Fclose(f);
    }
}

/// Writes @p fields of @p cells cells as the data file @p file, naming @p caseName in
/// /settings/Case File and, when given, @p flowTime in /settings/Data Variables.
inline void writeData(std::uint64_t cells, const std::vector<Field>& fields, const std::filesystem::path& file, const std::string& caseName,
                      std::optional<double> flowTime = std::nullopt) {
    using namespace detail;
    const std::string& origin = kOrigin;
    {
        const hid_t f = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        text(f, "/settings/Origin", origin);
        text(f, "/settings/Case File", caseName);
        if (flowTime) {
            // Fluent's rpvars as the room's data file has them: a Scheme list, the flow time first.
            char t[64];
            std::snprintf(t, sizeof(t), "%.17g", *flowTime);
            text(f, "/settings/Data Variables", std::string("(37 (\n           (flow-time ") + t + ")\n           (solvertime 0.)\n           (time-step 0)\n           (flow-time-step . 0)\n))");
        }
        std::map<int, std::string> lists;
        for (const Field& field : fields) {
            const std::string cellsGroup = "/results/1/phase-" + std::to_string(field.phase) + "/cells/";
            lists[field.phase] += field.name + ";";
            const std::vector<hsize_t> dims = field.components == 1 ? std::vector<hsize_t>{cells} : std::vector<hsize_t>{cells, static_cast<hsize_t>(field.components)};
            dataset(f, cellsGroup + field.name + "/1", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, field.values, dims, 1, cells);
        }
        for (const auto& [phase, list] : lists) text(f, "/results/1/phase-" + std::to_string(phase) + "/cells/fields", list);
        H5Fclose(f);
    }
}


/// Writes @p c as `<stem>.cas.h5` and @p fields as `<stem>.dat.h5` in @p folder.
inline void write(const Case& c, const std::vector<Field>& fields, const std::filesystem::path& folder, const std::string& stem) {
    writeCase(c, folder, stem);
    writeData(c.cellTypes.size(), fields, folder / (stem + ".dat.h5"), stem + ".cas.h5");
}

/// The linear field the tests sample: exact for cell centroids and point interpolation.
inline double linear(const glm::dvec3& p) { return 1.0 + 2.0 * p.x + 3.0 * p.y + 4.0 * p.z; }

/// SV_T (the linear field at each cell's centroid) and SV_U (a vector (T, 2T, 2T): magnitude 3T).
inline std::vector<Field> linearFields(const Case& c) {
    Field t{"SV_T", 1, {}, 1}, u{"SV_U", 3, {}, 1};
    for (const glm::dvec3& centre : c.centroids) {
        const double v = linear(centre);
        t.values.push_back(v);
        u.values.insert(u.values.end(), {v, 2 * v, 2 * v});
    }
    return {t, u};
}

}  // namespace bauvox::test::fluent
