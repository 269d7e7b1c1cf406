// readImageHeader (issue 20): images are judged by their first bytes before a decoder runs —
// real files of every taken format give their size; a foreign format, a size beyond the
// limit or a raster shorter than its header says are refused with the reason.
#include "maps/image_header.h"
#include "maps/map_server_format.h"

#include <QTemporaryDir>
#include <QtTest>

#include <opencv2/imgcodecs.hpp>

#include <fstream>

using namespace cairn::maps;

namespace {
std::string writeBytes(const QTemporaryDir &dir, const char *name, const std::string &bytes) {
  const std::string path = dir.filePath(name).toStdString();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}
}  // namespace

class TestImageHeader : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void realImagesOfEveryTakenFormat() {
    const cv::Mat gray(37, 53, CV_8UC1, cv::Scalar(200)), colour(37, 53, CV_8UC3, cv::Scalar(200, 180, 160));
    for (const char *name : {"plan.png", "plan.jpg", "plan.bmp", "plan.tif", "plan.pgm", "plan.ppm"}) {
      const std::string path = dir_.filePath(name).toStdString();
      QVERIFY2(cv::imwrite(path, QByteArray(name).endsWith(".ppm") ? colour : gray), name);
      std::string why;
      const ImageHeader h = readImageHeader(path, &why);
      QVERIFY2(!h.format.empty(), qPrintable(QString::fromStdString(name + (": " + why))));
      QCOMPARE(h.width, std::int64_t(53));
      QCOMPARE(h.height, std::int64_t(37));
    }
  }

  void foreignOversizedAndShortImagesAreRefused() {
    std::string why;
    // DICOM's signature at byte 128: what sent the map_server fuzzer's image into GDCM.
    QVERIFY(readImageHeader(writeBytes(dir_, "scan.pgm", std::string(128, '\0') + "DICM" + std::string(64, 'x')), &why)
                .format.empty());
    QVERIFY2(QString::fromStdString(why).contains("not a PNG"), why.c_str());
    // A PNG that claims 50,000 × 50,000 pixels in 33 bytes.
    std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\xc3\x50\0\0\xc3\x50\x08\0\0\0\0\0\0\0\0", 33);
    QVERIFY(readImageHeader(writeBytes(dir_, "huge.png", png), &why).format.empty());
    QVERIFY2(QString::fromStdString(why).contains("50000 x 50000 pixels: more than 100000000"), why.c_str());
    // A binary PGM of 100 × 100 with 50 bytes of pixels.
    QVERIFY(readImageHeader(writeBytes(dir_, "short.pgm", "P5\n100 100\n255\n" + std::string(50, '\x7f')), &why).format.empty());
    QVERIFY2(QString::fromStdString(why).contains("needs 10000 bytes of pixels, the file holds 50"), why.c_str());
    QVERIFY(readImageHeader(dir_.filePath("missing.png").toStdString(), &why).format.empty());
    QVERIFY(readImageHeader(writeBytes(dir_, "empty.png", ""), &why).format.empty());
  }

  // The map_server reader refuses such an image by name, before OpenCV is asked.
  void mapServerNamesTheRefusedImage() {
    writeBytes(dir_, "bomb.pgm", "P5\n2000 2000\n255\n" + std::string(16, '\0'));
    const std::string yaml = writeBytes(dir_, "bomb.yaml",
                                        "image: bomb.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    const auto map = readMapServerYaml(yaml);
    QVERIFY(!map);
    QVERIFY2(QString::fromStdString(map.error()).contains("bomb.pgm") &&
                 QString::fromStdString(map.error()).contains("needs 4000000 bytes"),
             map.error().c_str());
  }
};

QTEST_GUILESS_MAIN(TestImageHeader)
#include "test_image_header.moc"
