#include <bit>
#include <cstring>
#include <ostream>
#include <vector>

#include "bauvox/core/AtomicFile.hpp"
#include "bauvox/importers/PointCloudReader.hpp"

namespace bauvox::importers {

void writePly(const std::filesystem::path& file, const PointCloud& cloud) {
    static_assert(std::endian::native == std::endian::little, "the PLY writer copies little-endian values");
    std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by bauvox\nelement vertex " +
                         std::to_string(cloud.size()) + "\nproperty double x\nproperty double y\nproperty double z\n";
    for (const PointField& f : cloud.fields()) header += "property float " + f.name + "\n";
    header += "end_header\n";
    writeFileAtomically(file, [&](std::ostream& out) {
        out << header;
        const std::size_t record = 3 * sizeof(double) + cloud.fields().size() * sizeof(float);
        std::vector<char> buffer(record);
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const glm::dvec3& p = cloud.positions()[i];
            std::memcpy(buffer.data(), &p.x, 8);
            std::memcpy(buffer.data() + 8, &p.y, 8);
            std::memcpy(buffer.data() + 16, &p.z, 8);
            for (std::size_t f = 0; f < cloud.fields().size(); ++f) {
                const auto v = static_cast<float>(cloud.fields()[f].values[i]);
                std::memcpy(buffer.data() + 24 + 4 * f, &v, 4);
            }
            out.write(buffer.data(), static_cast<std::streamsize>(record));
        }
    });
}

}  // namespace bauvox::importers
