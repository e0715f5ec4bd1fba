#include <gtest/gtest.h>

#include <cmath>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/PointCloud.hpp"

using namespace bauvox;

TEST(PointCloud, KeepsDoublePrecisionCoordinatesAndNamedFields) {
    // Georeferenced coordinates: a float would lose everything below 6 cm here.
    PointCloud cloud({{636001.761, 848935.203, 406.26}, {637179.224, 849497.901, 520.51}});
    cloud.addField("intensity", {12.0, 250.0});
    EXPECT_EQ(cloud.size(), 2u);
    EXPECT_EQ(cloud.positions()[0].x, 636001.761);
    EXPECT_EQ(cloud.bounds().max, glm::dvec3(637179.224, 849497.901, 520.51));
    ASSERT_NE(cloud.field("intensity"), nullptr);
    EXPECT_EQ(cloud.field("intensity")->values[1], 250.0);
    EXPECT_EQ(cloud.field("classification"), nullptr);
    EXPECT_EQ(cloud.columnNames(), (std::vector<std::string>{"x", "y", "z", "intensity"}));
}

TEST(PointCloud, RefusesInconsistentFields) {
    PointCloud cloud({{0, 0, 0}, {1, 1, 1}});
    EXPECT_THROW(cloud.addField("intensity", {1.0}), Error);
    EXPECT_THROW(cloud.addField("", {1.0, 2.0}), Error);
    EXPECT_THROW(cloud.addField("z", {1.0, 2.0}), Error);
    cloud.addField("intensity", {1.0, 2.0});
    EXPECT_THROW(cloud.addField("intensity", {1.0, 2.0}), Error);
    EXPECT_THROW(PointCloud({{0, std::nan(""), 0}}), Error);
    EXPECT_TRUE(PointCloud().bounds().empty());
}
