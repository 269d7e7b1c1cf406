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
    QCOMPARE(sim_eeprom_open(e, path.c_str()), 0);
    uint8_t b[4] = {0};
    QCOMPARE(sim_eeprom_read(e, 0, b, 4), 0);
    QCOMPARE(int(b[0]), 0xFF);  // missing file reads as erased
    const uint8_t data[] = {1, 2, 3};
    QCOMPARE(sim_eeprom_write(e, 10, data, 3), 0);
    QVERIFY(QFile::exists(QString::fromStdString(path)));
    QVERIFY(!QFile::exists(QString::fromStdString(path + ".tmp")));
    QCOMPARE(QFileInfo(QString::fromStdString(path)).size(), qint64(SIM_EEPROM_BYTES));
    QCOMPARE(sim_eeprom_open(e, path.c_str()), 0);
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
    std::vector<uint8_t> out;
    cr_world_robot *robot = cr_world_robot_create_in(world, pose, &config, 5, path.c_str(), sink, &out, nullptr, 0);
    QVERIFY(robot);
    QCOMPARE(corruptDetail(parseReports(out)), int(CR_EEPROM_FAULT_CRC));
    QCOMPARE(bootCount(parseReports(out)), 1);
    cr_world_robot_destroy(robot);
  }
};

QTEST_APPLESS_MAIN(TestFwEeprom)
#include "test_fw_eeprom.moc"
