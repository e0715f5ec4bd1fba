// main() of the viewer's widget tests: a QApplication with the OpenGL 4.5 core default format the
// viewer uses (bauvox view sets the same), settings kept away from the user's, then GoogleTest.

#include <gtest/gtest.h>

#include <QApplication>
#include <QStandardPaths>
#include <QSurfaceFormat>

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    QSurfaceFormat format;
    format.setVersion(4, 5);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    QSurfaceFormat::setDefaultFormat(format);
    QStandardPaths::setTestModeEnabled(true);  // recent files etc. go to a test location
    QCoreApplication::setOrganizationName(QStringLiteral("bauvox-tests"));
    QCoreApplication::setApplicationName(QStringLiteral("bauvox-tests"));
    QApplication app(argc, argv);
    return RUN_ALL_TESTS();
}
