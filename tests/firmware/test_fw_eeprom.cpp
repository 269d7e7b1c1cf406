// EEPROM emulation: persistence across restarts, boot_count, defaults, corruption
// handling, and the host's file backing (atomic replace).
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>

#include "cr_eeprom.h"
#include "eeprom_file.h"
#include "fake_robot.h"
#include "sim/world.h"
#include "world_robot.h"

namespace {
int bootCount(const std::vector<Report> &reports) {
  const Report *boot = findReport(reports, CR_PT_BOOT_UP);
  return boot ? boot->payload[8] | boot->payload[9] << 8 : -1;
}

// The eeprom_corrupt detail among the reports, -1 when there is none.
int corruptDetail(const std::vector<Report> &reports) {
  for (const auto &r : reports)
    if (r.type == CR_PT_ERROR && r.payload[1] == CR_ERR_EEPROM_CORRUPT) return r.payload[2] | r.payload[3] << 8;
  return -1;
}

std::vector<uint8_t> settingsOf(FakeRobot &r, uint8_t m) {
  auto reports = r.command(CR_PT_GET_MODULE_SETTINGS, {m});
  const Report *s = findReport(reports, uint8_t(CR_PT_MODULE_SETTINGS_BASE + m));
  return s ? s->payload : std::vector<uint8_t>{};
}

// Recomputes the image CRC after a deliberate edit, so only the edit is wrong.
void fixCrc(std::vector<uint8_t> &image) {
  const int body = image[6] | image[7] << 8;
  const int total = 8 + body;
  const uint16_t crc = cr_crc16_ccitt(image.data(), uint16_t(total - 2), 0xFFFF);
  image[size_t(total - 2)] = uint8_t(crc & 0xFF);
  image[size_t(total - 1)] = uint8_t(crc >> 8);
}

size_t sink(void *ctx, const uint8_t *b, size_t n) {
  auto *out = static_cast<std::vector<uint8_t> *>(ctx);
  out->insert(out->end(), b, b + n);
  return n;
}

QByteArray readAll(const QString &path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray("(unreadable)");
}

void writeAll(const QString &path, const QByteArray &bytes) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
  QCOMPARE(f.write(bytes), bytes.size());
}

// Starts and destroys a simulated robot on the EEPROM file path; false with the reason.
bool startRobot(const QString &path, QString *reason = nullptr, std::vector<uint8_t> *reports = nullptr) {
  static const auto world = cairn::sim::World::load(CAIRN_SOURCE_DIR "/resources/maps/room.xml").value();
  const double pose[3] = {0.0, 0.0, 0.0};
  sim_config config;
  sim_config_defaults(&config);
  std::vector<uint8_t> out;
  char error[1600] = "";
  cr_world_robot *robot = cr_world_robot_create_in(world, pose, &config, 5, path.toLocal8Bit().constData(), sink,
                                                   reports ? reports : &out, error, sizeof error);
  if (reason) *reason = QString::fromLocal8Bit(error);
  if (!robot) return false;
  cr_world_robot_destroy(robot);
  return true;
}
}  // namespace

class TestFwEeprom : public QObject {
  Q_OBJECT
 private slots:
  void blankEepromGivesDefaultsQuietly() {
    FakeRobot r;
    QCOMPARE(r.robot->eeprom_status, -1);
    QCOMPARE(corruptDetail(r.reports()), -1);
    QCOMPARE(bootCount(r.reports()), 1);
    QCOMPARE(r.hw.eeprom[0], uint8_t('C'));  // written at once
  }

  void bootCountIncrementsOnEveryStart() {
    FakeRobot r;
    for (int expected = 2; expected <= 5; ++expected) {
      r.restart();
      QCOMPARE(bootCount(r.reports()), expected);
      QCOMPARE(r.robot->eeprom_status, 0);
    }
  }

  void settingsSurviveARestart() {
    FakeRobot r;
    auto imu = settingsOf(r, CR_MOD_IMU);
    imu[3] = 99;
    imu[4] = 0xD0;  // gyro_range 2000
    imu[5] = 0x07;
    imu[6] = 16;  // accel_range
    QCOMPARE(ackStatus(r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_IMU, imu), CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_IMU), 0);
    auto dr = settingsOf(r, CR_MOD_DEAD_RECKONING);
    const float base = 0.42f;
    std::memcpy(&dr[14], &base, 4);
    r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_DEAD_RECKONING, dr);
    r.restart();
    QCOMPARE(settingsOf(r, CR_MOD_IMU), imu);
    QCOMPARE(settingsOf(r, CR_MOD_DEAD_RECKONING), dr);
    QCOMPARE(r.robot->dead_reckoning.settings.wheel_base_m, 0.42f);
    // Defaults restored by command are stored too.
    const auto defaultImu = std::vector<uint8_t>{1, 1, 1, 5, 0xFA, 0x00, 2};
    QCOMPARE(ackStatus(r.command(CR_PT_DEFAULT_MODULE_SETTINGS, {CR_MOD_IMU}), CR_PT_DEFAULT_MODULE_SETTINGS), 0);
    r.restart();
    QCOMPARE(settingsOf(r, CR_MOD_IMU), defaultImu);
    QCOMPARE(settingsOf(r, CR_MOD_DEAD_RECKONING), dr);  // the other module kept its update
  }

  void startIdOverridesTheStoredId() {
    FakeRobot r(5);
    auto comm = settingsOf(r, CR_MOD_COMMUNICATION);
    comm[4] = 9;
    r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_COMMUNICATION, comm);
    r.id = 0;  // keep the stored ID
    r.restart();
    QCOMPARE(int(cr_robot_id(r.robot)), 9);
    r.id = 6;
    r.restart();
    QCOMPARE(int(cr_robot_id(r.robot)), 6);
    QCOMPARE(int(r.reports().front().src), 6);
  }

  void corruptImagesFallBackToDefaultsWithAnError() {
    struct Damage {
      const char *what;
      int detail;
      void (*apply)(std::vector<uint8_t> &);
    };
    const Damage damages[] = {
        {"flipped body byte", CR_EEPROM_FAULT_CRC, [](std::vector<uint8_t> &e) { e[20] ^= 0x5A; }},
        {"bad magic", CR_EEPROM_FAULT_MAGIC, [](std::vector<uint8_t> &e) { e[0] = 'X'; }},
        {"other layout version", CR_EEPROM_FAULT_VERSION, [](std::vector<uint8_t> &e) { e[4] = 9; }},
        {"impossible length", CR_EEPROM_FAULT_CRC,
         [](std::vector<uint8_t> &e) {
           e[6] = 0xFF;
           e[7] = 0x7F;
         }},
        {"value out of range, CRC fine", CR_EEPROM_FAULT_VALUE,
         [](std::vector<uint8_t> &e) {
           e[10] = 7;  // enable of the first module
           fixCrc(e);
         }},
        {"zeroed", CR_EEPROM_FAULT_MAGIC, [](std::vector<uint8_t> &e) { std::fill(e.begin(), e.end(), 0); }},
    };
    for (const auto &d : damages) {
      FakeRobot r;
      auto imu = settingsOf(r, CR_MOD_IMU);
      const auto defaults = imu;
      imu[3] = 33;
      r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_IMU, imu);
      r.restart();
      QCOMPARE(bootCount(r.reports()), 2);
      d.apply(r.hw.eeprom);
      r.restart();
      QVERIFY2(corruptDetail(r.reports()) == d.detail, d.what);
      QCOMPARE(bootCount(r.reports()), 1);
      QCOMPARE(settingsOf(r, CR_MOD_IMU), defaults);
      // The defaults were written back: the next start is clean again.
      r.restart();
      QCOMPARE(corruptDetail(r.reports()), -1);
      QCOMPARE(bootCount(r.reports()), 2);
    }
  }

  void storageFailures() {
    FakeRobot r;
    r.hw.eepromFails = true;
    auto imu = settingsOf(r, CR_MOD_IMU);
    imu[3] = 12;
    QCOMPARE(ackStatus(r.command(CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_IMU, imu), CR_PT_UPDATE_SETTINGS_BASE + CR_MOD_IMU),
             int(CR_ACK_STORAGE_FAILED));
    QCOMPARE(settingsOf(r, CR_MOD_IMU), imu);  // applied in RAM all the same
    r.restart();                               // unreadable EEPROM: defaults, an error, and the robot still runs
    QCOMPARE(corruptDetail(r.reports()), int(CR_EEPROM_FAULT_READ));
    r.tick(10);
    QVERIFY(countReports(r.reports(), CR_PT_MODULE_DATA_BASE + CR_MOD_DEAD_RECKONING) > 0);
  }

  void imageFitsTheDeclaredSize() {
    FakeRobot r;
    const int total = 8 + (r.hw.eeprom[6] | r.hw.eeprom[7] << 8);
    QVERIFY(total <= int(CR_EEPROM_IMAGE_MAX));
    QVERIFY(std::all_of(r.hw.eeprom.begin() + total, r.hw.eeprom.end(), [](uint8_t b) { return b == 0xFF; }));
  }

  void fileBackedEepromIsReplacedAtomically() {
    QTemporaryDir dir;
    const std::string path = (dir.path() + "/robot-5.eeprom").toStdString();
    auto *e = new sim_eeprom;
    char error[1200] = "";
    QCOMPARE(sim_eeprom_open(e, path.c_str(), error, sizeof error), 0);
    uint8_t b[4] = {0};
    QCOMPARE(sim_eeprom_read(e, 0, b, 4), 0);
    QCOMPARE(int(b[0]), 0xFF);  // missing file reads as erased
    const uint8_t magic[] = {'C', 'R', 'N', 'E'};
    QCOMPARE(sim_eeprom_write(e, 0, magic, 4), 0);
    const uint8_t data[] = {1, 2, 3};
    QCOMPARE(sim_eeprom_write(e, 10, data, 3), 0);
    QVERIFY(QFile::exists(QString::fromStdString(path)));
    QVERIFY(!QFile::exists(QString::fromStdString(path + ".tmp")));
    QCOMPARE(QFileInfo(QString::fromStdString(path)).size(), qint64(SIM_EEPROM_BYTES));
    QCOMPARE(sim_eeprom_open(e, path.c_str(), error, sizeof error), 0);
    QCOMPARE(sim_eeprom_read(e, 10, b, 3), 0);
    QCOMPARE(int(b[2]), 3);
    QVERIFY(sim_eeprom_write(e, 1022, data, 3) != 0);  // past the end
    delete e;

    // A simulated robot on that file: boot_count survives, corruption is reported.
    QFile::remove(QString::fromStdString(path));
    const auto world = cairn::sim::World::load(CAIRN_SOURCE_DIR "/resources/maps/room.xml").value();
    const double pose[3] = {0.0, 0.0, 0.0};
    sim_config config;
    sim_config_defaults(&config);
    for (int expected = 1; expected <= 3; ++expected) {
      std::vector<uint8_t> out;
      cr_world_robot *robot = cr_world_robot_create_in(world, pose, &config, 5, path.c_str(), sink, &out, nullptr, 0);
      QVERIFY(robot);
      QCOMPARE(bootCount(parseReports(out)), expected);
      cr_world_robot_destroy(robot);
    }
    {
      std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(30);
      f.put(char(0x77));
    }
    const QByteArray corrupt = readAll(QString::fromStdString(path));
    std::vector<uint8_t> out;
    cr_world_robot *robot = cr_world_robot_create_in(world, pose, &config, 5, path.c_str(), sink, &out, nullptr, 0);
    QVERIFY(robot);
    QCOMPARE(corruptDetail(parseReports(out)), int(CR_EEPROM_FAULT_CRC));
    QCOMPARE(bootCount(parseReports(out)), 1);
    // The corrupt image is kept as a copy before the defaults replace it.
    const QString copy = QString::fromStdString(path + ".corrupt");
    QVERIFY(cr_world_robot_eeprom_copy(robot));
    QCOMPARE(QString::fromUtf8(cr_world_robot_eeprom_copy(robot)), copy);
    QCOMPARE(readAll(copy), corrupt);
    QVERIFY(readAll(QString::fromStdString(path)) != corrupt);
    cr_world_robot_destroy(robot);
  }

  void corruptImagesAreCopiedWithoutReplacingEarlierCopies() {
    QTemporaryDir dir;
    const QString path = dir.filePath("robot-5.eeprom");
    QVERIFY(startRobot(path));  // a fresh image
    QByteArray first = readAll(path);
    first[20] = char(first[20] ^ 0x55);
    writeAll(path, first);
    QVERIFY(startRobot(path));
    QByteArray second = readAll(path);
    QVERIFY(second != first);  // defaults written
    second[40] = char(second[40] ^ 0x55);
    writeAll(path, second);
    QVERIFY(startRobot(path));
    QCOMPARE(readAll(path + ".corrupt"), first);
    QCOMPARE(readAll(path + ".corrupt.2"), second);
    // An image of another layout version is judged by the firmware, and copied too.
    QByteArray other = readAll(path);
    other[4] = char(CR_EEPROM_LAYOUT_VERSION + 1);
    writeAll(path, other);
    QVERIFY(startRobot(path));
    QCOMPARE(readAll(path + ".corrupt.3"), other);
  }

  // Issue 20: --eeprom pointed at a database replaced it with a 1 KB image.
  void refusesAFileThatIsNoImageAndLeavesItUntouched() {
    QTemporaryDir dir;
    QByteArray database("SQLite format 3", 16);
    database.resize(4400 * 1024);
    for (qsizetype i = 16; i < database.size(); ++i) database[i] = char((i * 131) >> 3);
    QByteArray text(int(SIM_EEPROM_BYTES), 'x');  // the right size, no magic
    QByteArray shortImage("CRNE", 4);             // the magic, not the size
    shortImage.resize(100);
    const struct {
      const char *name;
      QByteArray content;
    } cases[] = {{"database.db", database}, {"notes.txt", text}, {"short.eeprom", shortImage}, {"empty.eeprom", QByteArray()}};
    for (const auto &c : cases) {
      const QString path = dir.filePath(QString::fromLatin1(c.name));
      writeAll(path, c.content);
      char error[1200] = "";
      auto *e = new sim_eeprom;
      QCOMPARE(sim_eeprom_open(e, path.toLocal8Bit().constData(), error, sizeof error), -1);
      delete e;
      QVERIFY2(QByteArray(error).contains(path.toLocal8Bit()), error);
      QVERIFY2(QByteArray(error).contains("not a Cairn EEPROM image"), error);
      QString reason;
      QVERIFY(!startRobot(path, &reason));
      QVERIFY2(reason.contains("not a Cairn EEPROM image"), qPrintable(reason));
      QVERIFY2(readAll(path) == c.content, c.name);  // byte-identical
      QVERIFY(!QFile::exists(path + ".tmp"));
      QVERIFY(!QFile::exists(path + ".corrupt"));
    }
    // A directory is no image either.
    QString reason;
    QVERIFY(!startRobot(dir.path(), &reason));
    QVERIFY2(reason.contains("is a directory"), qPrintable(reason));
  }

  void aMissingDirectoryIsNotCreated() {
    QTemporaryDir dir;
    const QString path = dir.filePath("no/such/robot-5.eeprom");
    QString reason;
    QVERIFY(!startRobot(path, &reason));
    QVERIFY2(reason.contains("directory " + dir.filePath("no/such") + " does not exist"), qPrintable(reason));
    QVERIFY(!QFileInfo::exists(dir.filePath("no")));
  }

  void aValidImageRoundTrips() {
    QTemporaryDir dir;
    const QString path = dir.filePath("robot-5.eeprom");
    QVERIFY(startRobot(path));
    const QByteArray image = readAll(path);
    QCOMPARE(image.size(), qsizetype(SIM_EEPROM_BYTES));
    QVERIFY(image.startsWith("CRNE"));
    // Loaded and written back: only boot_count (bytes 8, 9) and the CRC change.
    std::vector<uint8_t> out;
    QVERIFY(startRobot(path, nullptr, &out));
    QCOMPARE(bootCount(parseReports(out)), 2);
    QCOMPARE(corruptDetail(parseReports(out)), -1);
    const QByteArray again = readAll(path);
    QCOMPARE(again.size(), image.size());
    const int total = 8 + (uint8_t(image[6]) | uint8_t(image[7]) << 8);
    for (int i = 0; i < image.size(); ++i)
      if (i != 8 && i != 9 && i != total - 2 && i != total - 1) QVERIFY2(again[i] == image[i], qPrintable(QString::number(i)));
    QVERIFY(!QFile::exists(path + ".tmp"));
    QVERIFY(!QFile::exists(path + ".corrupt"));
  }
};

QTEST_APPLESS_MAIN(TestFwEeprom)
#include "test_fw_eeprom.moc"
