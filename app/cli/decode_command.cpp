// `cairn decode`: a sniffer on the radio. Frames a raw byte stream from stdin and prints
// one JSON object per line per accepted packet and per rejected frame, then a summary.
#include "cli/option_parser.h"
#include "cli/subcommands.h"

#include "protocol/layout_loader.h"
#include "protocol/packet_framer.h"
#include "protocol/payload_codec.h"
#include "common/json_text.h"

#include <QTextStream>

#include <cstdio>
#include <string>

namespace cairn::cli {

namespace {

void appendJsonNumber(std::string &out, const FieldSpec &spec, double v) {
  const std::string text = formatValue(spec, v);
  out += (text == "NaN" || text.find("Infinity") != std::string::npos) ? "null" : text;
}

class JsonLinesSink final : public FrameSink {
 public:
  JsonLinesSink(const ProtocolLayout &layout, bool showGarbage) : layout_(layout), showGarbage_(showGarbage) {}

  void onPacket(const Packet &p, uint64_t offset) override {
    std::string line = "{\"ok\":true,\"offset\":" + std::to_string(offset) + ",\"kind\":\"" + std::string(toString(p.kind)) +
                       "\",\"dst\":" + std::to_string(p.dst) + ",\"src\":" + std::to_string(p.src) +
                       ",\"type\":" + std::to_string(p.type) + ",\"payload\":\"";
    static const char *hex = "0123456789abcdef";
    for (uint8_t b : p.payload()) {
      line += hex[b >> 4];
      line += hex[b & 15];
    }
    line += '"';
    if (const PacketLayout *layout = layout_.find(p.kind, p.type)) {
      line += ",\"name\":";
      appendJsonString(line, layout->name);
      const DecodedPayload d = decodePayload(*layout, p.payload());
      if (d.ok()) {
        line += ",\"fields\":{";
        for (std::size_t i = 0; i < d.fields.size(); ++i) {
          const FieldValue &f = d.fields[i];
          if (i) line += ',';
          appendJsonString(line, f.name);
          line += ':';
          if (f.repeated) line += '[';
          for (std::size_t k = 0; k < f.values.size(); ++k) {
            if (k) line += ',';
            appendJsonNumber(line, *f.spec, f.values[k]);
          }
          if (f.repeated) line += ']';
        }
        line += '}';
        ++decoded_;
      } else {
        line += ",\"decode_error\":";
        appendJsonString(line, d.error);
        ++decodeErrors_;
      }
    } else {
      ++unknownType_;
    }
    line += "}\n";
    std::fwrite(line.data(), 1, line.size(), stdout);
  }

  void onRejection(const Rejection &r) override {
    if (r.reason == RejectReason::Garbage && !showGarbage_) return;
    std::string line = "{\"ok\":false,\"reason\":\"" + std::string(toString(r.reason)) +
                       "\",\"offset\":" + std::to_string(r.offset) + ",\"length\":" + std::to_string(r.length) + "}\n";
    std::fwrite(line.data(), 1, line.size(), stdout);
  }

  std::string summary(const FramerStats &s) const {
    std::string line = "{\"summary\":{\"bytes\":" + std::to_string(s.bytes) + ",\"packets\":" + std::to_string(s.packets) +
                       ",\"decoded\":" + std::to_string(decoded_) + ",\"decode_errors\":" + std::to_string(decodeErrors_) +
                       ",\"unknown_type\":" + std::to_string(unknownType_) +
                       ",\"garbage_bytes\":" + std::to_string(s.garbageBytes) + ",\"rejected\":{";
    bool first = true;
    for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
      if (!first) line += ',';
      first = false;
      line += '"' + std::string(toString(static_cast<RejectReason>(i))) + "\":" + std::to_string(s.rejected[i]);
    }
    return line + "}}}\n";
  }

 private:
  const ProtocolLayout &layout_;
  bool showGarbage_;
  uint64_t decoded_ = 0, decodeErrors_ = 0, unknownType_ = 0;
};

}  // namespace

int runDecodeCommand(const QStringList &args) {
  QTextStream err(stderr);
  OptionParser parser({"decode",
                       "[--id N] [--layout FILE] [--show-garbage]",
                       "Reads a raw byte stream on standard input and prints one JSON object per line:\n"
                       "  accepted packets  {\"ok\":true,\"kind\",\"dst\",\"src\",\"type\",\"payload\" (hex),\"fields\"}\n"
                       "  rejected frames   {\"ok\":false,\"reason\",\"offset\",\"length\"}\n"
                       "then {\"summary\":{…}} with the counts.",
                       {{"id", "N", "keep only frames for device N and broadcast (default: every destination)"},
                        {"layout", "FILE", "protocol layout file (default: the built-in Cairn robot layout)"},
                        {"show-garbage", nullptr, "also print runs of bytes skipped between frames"}},
                       {}});
  if (const auto exit = parser.parse(args)) return *exit;
  FramerOptions options;
  if (parser.isSet("id")) {
    bool ok = false;
    const int id = parser.value("id").toInt(&ok);
    if (!ok || id < 1 || id > 255) return parser.usageError("--id needs a device ID 1–255, got '" + parser.value("id") + "'");
    options.filterDestination = true;
    options.ownId = static_cast<uint8_t>(id);
  }
  const QString layoutPath = parser.value("layout");
  const bool showGarbage = parser.isSet("show-garbage");
  ProtocolLayoutPtr layout = builtinRobotLayout();
  if (!layoutPath.isEmpty()) {
    auto loaded = loadLayoutFile(layoutPath);
    if (!loaded.ok()) {
      err << "cairn decode: " << loaded.error << "\n";
      return 1;
    }
    layout = loaded.layout;
  }

  PacketFramer framer(options);
  JsonLinesSink sink(*layout, showGarbage);
  std::vector<uint8_t> buffer(1 << 16);
  while (true) {
    const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), stdin);
    if (n > 0) framer.feed(std::span(buffer.data(), n), sink);
    if (n < buffer.size()) {
      if (std::ferror(stdin)) {
        err << "cairn decode: reading standard input failed\n";
        return 1;
      }
      if (std::feof(stdin)) break;
    }
  }
  framer.finish(sink);
  const std::string summary = sink.summary(framer.stats());
  std::fwrite(summary.data(), 1, summary.size(), stdout);
  std::fflush(stdout);
  return 0;
}

}  // namespace cairn::cli
