// The MCAP writer's record layout (study/mcap_writer.hpp, docs/replay.md "The file"): magic at
// both ends, the footer pointing at the summary, the CRCs verified with zlib, chunk indexes
// pointing at chunks and message indexes pointing at messages; and a flight's file.
#include <isa-l/crc.h>
#include <zlib.h>
#include <zstd.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <unistd.h>
#include <limits>
#include <random>
#include <map>
#include <string>

#include "test_helpers.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/study/flight_mcap.hpp"
#include "y6sim/study/mcap_writer.hpp"
#include "y6sim/study/output.hpp"

namespace y6sim {
namespace {

using test::le;
std::uint32_t zcrc(const std::string& b, std::size_t from, std::size_t to) {
  return static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(b.data()) + from,
                                          static_cast<uInt>(to - from)));
}
struct Record {
  std::uint8_t op;
  std::size_t at, body, length;  ///< record start, body start, body length
};
/// The records of [from, to).
std::vector<Record> records(const std::string& b, std::size_t from, std::size_t to) {
  std::vector<Record> out;
  for (std::size_t at = from; at < to;) {
    const auto op = static_cast<std::uint8_t>(b.at(at));
    const std::size_t n = le(b, at + 1, 8);
    out.push_back({op, at, at + 9, n});
    at += 9 + n;
    EXPECT_LE(at, to);
  }
  return out;
}

std::string tinyFile(std::size_t chunk_bytes, bool zstd = false) {
  McapWriter w("", "test", chunk_bytes, zstd);
  const auto s = w.addSchema("t.S", "jsonschema", "{}");
  const auto a = w.addChannel(s, "/a", "json");
  const auto c = w.addChannel(s, "/b", "json");
  for (int i = 0; i < 100; ++i) {
    w.addMessage(a, 1000u * i, 1000u * i, "{\"i\":" + std::to_string(i) + "}");
    if (i % 2 == 0) w.addMessage(c, 1000u * i, 1000u * i, "{}");
  }
  w.addMetadata("m", {{"k", "v"}});
  w.addAttachment("x.txt", "text/plain", 0, "hello");
  return w.finish();
}

TEST(McapWriter, MagicFooterSummaryAndCrcs) {
  const std::string f = tinyFile(256);  // small chunks: several of them
  ASSERT_GT(f.size(), 16u + 9u + 20u);
  EXPECT_EQ(0, std::memcmp(f.data(), kMcapMagic, 8));
  EXPECT_EQ(0, std::memcmp(f.data() + f.size() - 8, kMcapMagic, 8));
  EXPECT_EQ(static_cast<unsigned char>(f[0]), 0x89u);
  EXPECT_EQ(f.substr(1, 4), "MCAP");
  // Footer: opcode 0x02, length 20, then summary start, summary offset start, summary CRC.
  const std::size_t footer = f.size() - 8 - 29;
  ASSERT_EQ(f[footer], '\x02');
  EXPECT_EQ(le(f, footer + 1, 8), 20u);
  const std::size_t summary = le(f, footer + 9, 8), offsets = le(f, footer + 17, 8);
  ASSERT_GT(summary, 0u);
  ASSERT_LT(summary, offsets);
  ASSERT_LT(offsets, footer);
  EXPECT_EQ(le(f, footer + 25, 4), zcrc(f, summary, footer + 25));
  // Data End just before the summary, its CRC over everything before it.
  const std::vector<Record> data = records(f, 8, summary);
  ASSERT_FALSE(data.empty());
  EXPECT_EQ(data.front().op, 0x01);  // Header
  const Record& end = data.back();
  ASSERT_EQ(end.op, 0x0F);
  EXPECT_EQ(le(f, end.body, 4), zcrc(f, 0, end.at));

  // The summary: schemas, channels, statistics, chunk indexes, attachment and metadata indexes.
  std::map<int, int> count;
  std::vector<Record> chunk_indexes;
  for (const Record& r : records(f, summary, offsets)) {
    ++count[r.op];
    if (r.op == 0x08) chunk_indexes.push_back(r);
    if (r.op == 0x0B) {
      EXPECT_EQ(le(f, r.body, 8), 150u);     // messages
      EXPECT_EQ(le(f, r.body + 8, 2), 1u);   // schemas
      EXPECT_EQ(le(f, r.body + 10, 4), 2u);  // channels
      EXPECT_EQ(le(f, r.body + 14, 4), 1u);  // attachments
      EXPECT_EQ(le(f, r.body + 18, 4), 1u);  // metadata
      EXPECT_EQ(le(f, r.body + 26, 8), 0u);      // first log time
      EXPECT_EQ(le(f, r.body + 34, 8), 99000u);  // last log time
    }
  }
  EXPECT_EQ(count[0x03], 1);
  EXPECT_EQ(count[0x04], 2);
  EXPECT_EQ(count[0x0B], 1);
  EXPECT_EQ(count[0x0A], 1);
  EXPECT_EQ(count[0x0D], 1);
  ASSERT_GT(chunk_indexes.size(), 2u);
  // Summary offsets: one per group, each pointing at records of its opcode.
  for (const Record& r : records(f, offsets, footer)) {
    ASSERT_EQ(r.op, 0x0E);
    const auto group = static_cast<std::uint8_t>(f[r.body]);
    const std::size_t start = le(f, r.body + 1, 8), length = le(f, r.body + 9, 8);
    for (const Record& g : records(f, start, start + length)) EXPECT_EQ(g.op, group);
  }
  // Each chunk index points at a chunk whose CRC verifies, and its message indexes at messages.
  std::size_t messages = 0;
  for (const Record& ci : chunk_indexes) {
    const std::size_t chunk = le(f, ci.body + 16, 8);
    ASSERT_EQ(f[chunk], '\x06');
    EXPECT_EQ(9 + le(f, chunk + 1, 8), le(f, ci.body + 24, 8));
    const std::size_t c = chunk + 9;
    const std::size_t size = le(f, c + 16, 8);
    const std::size_t compression_length = le(f, c + 28, 4);
    EXPECT_EQ(compression_length, 0u);
    const std::size_t recs = c + 32 + compression_length + 8;
    EXPECT_EQ(le(f, c + 32 + compression_length, 8), size);
    EXPECT_EQ(le(f, c + 24, 4), zcrc(f, recs, recs + size));
    const std::size_t map_bytes = le(f, ci.body + 32, 4);
    for (std::size_t e = ci.body + 36; e < ci.body + 36 + map_bytes; e += 10) {
      const std::size_t idx = le(f, e + 2, 8);
      ASSERT_EQ(f[idx], '\x07');
      EXPECT_EQ(le(f, idx + 9, 2), le(f, e, 2));  // channel id
      const std::size_t n = le(f, idx + 11, 4);
      for (std::size_t k = idx + 15; k < idx + 15 + n; k += 16) {
        const std::size_t m = recs + le(f, k + 8, 8);
        EXPECT_EQ(f[m], '\x05');
        EXPECT_EQ(le(f, m + 9, 2), le(f, e, 2));    // the message's channel
        EXPECT_EQ(le(f, m + 15, 8), le(f, k, 8));   // its log time
        ++messages;
      }
    }
  }
  EXPECT_EQ(messages, 150u);
}

// The writer's CRC-32 is ISA-L's crc32_gzip_refl (docs/replay.md, "The file"): zlib's CRC, value
// for value, from any starting CRC, at any length and alignment.
TEST(McapWriter, IsaLCrcIsZlibs) {
  std::mt19937_64 g(7);
  std::string buf(std::size_t{3} << 20, '\0');
  for (char& c : buf) c = static_cast<char>(g());
  const auto* p = reinterpret_cast<const unsigned char*>(buf.data());
  for (int i = 0; i < 20000; ++i) {
    const std::size_t from = g() % 64, n = i < 100 ? static_cast<std::size_t>(i) : g() % (i % 10 == 0 ? 200000 : 5000);
    const auto start = static_cast<std::uint32_t>(g());
    ASSERT_EQ(crc32_gzip_refl(start, p + from, n), static_cast<std::uint32_t>(crc32_z(start, p + from, n)))
        << "from " << from << ", " << n << " bytes";
  }
  EXPECT_EQ(crc32_gzip_refl(0, p, buf.size()), static_cast<std::uint32_t>(crc32_z(0, p, buf.size())));
  EXPECT_EQ(crc32_gzip_refl(0, reinterpret_cast<const unsigned char*>("123456789"), 9), 0xCBF43926u);  // the check value
}

// Chunks of the default size (about 1 MiB, their CRC taken 16 KiB at a time as they fill, the
// data section's combined from theirs): every CRC verifies with zlib in one pass.
TEST(McapWriter, CrcsOfLargeChunksVerifyWithZlib) {
  McapWriter w("", "test");
  const auto s = w.addSchema("t.S", "jsonschema", "{}");
  const auto a = w.addChannel(s, "/a", "json");
  std::mt19937_64 g(3);
  for (int i = 0; i < 3000; ++i) {
    std::string m(100 + g() % 1900, 'x');
    for (char& c : m) c = static_cast<char>('a' + g() % 26);
    w.addMessage(a, 1000u * i, 1000u * i, m);
  }
  w.addAttachment("a.txt", "text/plain", 0, std::string(70000, 'a'));
  const std::string f = w.finish();
  const std::size_t footer = f.size() - 8 - 29;
  const std::size_t summary = le(f, footer + 9, 8);
  EXPECT_EQ(le(f, footer + 25, 4), zcrc(f, summary, footer + 25));
  const std::vector<Record> data = records(f, 8, summary);
  ASSERT_EQ(data.back().op, 0x0F);
  EXPECT_EQ(le(f, data.back().body, 4), zcrc(f, 0, data.back().at));
  int chunks = 0, attachments = 0;
  for (const Record& r : data) {
    if (r.op == 0x06) {
      ++chunks;
      const std::size_t size = le(f, r.body + 16, 8);
      const std::size_t recs = r.body + 32 + 8;  // no compression
      EXPECT_EQ(le(f, r.body + 24, 4), zcrc(f, recs, recs + size));
    }
    if (r.op == 0x09) {
      ++attachments;
      EXPECT_EQ(le(f, r.body + r.length - 4, 4), zcrc(f, r.body, r.body + r.length - 4));
    }
  }
  EXPECT_GE(chunks, 3);
  EXPECT_EQ(attachments, 1);
}

TEST(McapWriter, KnownBytesOfAnEmptyFile) {
  McapWriter w("", "ab");
  const std::string f = w.finish();
  // Magic; Header (opcode 1, length 10: profile "" and library "ab").
  const std::string head("\x89MCAP0\r\n\x01\x0a\0\0\0\0\0\0\0\0\0\0\0\x02\0\0\0ab", 8 + 9 + 10);
  EXPECT_EQ(f.substr(0, head.size()), head);
  // Then Data End (opcode 0x0F, length 4, the CRC of the 27 bytes before it).
  ASSERT_EQ(f[27], '\x0f');
  EXPECT_EQ(le(f, 28, 8), 4u);
  EXPECT_EQ(le(f, 36, 4), zcrc(f, 0, 27));
  // Summary: the Statistics alone (no schema, channel or chunk), one Summary Offset, Footer, magic.
  ASSERT_EQ(f[40], '\x0b');
  const std::size_t stats_length = 8 + 2 + 4 * 4 + 8 + 8 + 4;
  EXPECT_EQ(le(f, 41, 8), stats_length);
  const std::size_t offsets = 40 + 9 + stats_length;
  ASSERT_EQ(f[offsets], '\x0e');
  EXPECT_EQ(f[offsets + 9], '\x0b');
  EXPECT_EQ(le(f, offsets + 10, 8), 40u);
  EXPECT_EQ(le(f, offsets + 18, 8), 9 + stats_length);
  const std::size_t footer = offsets + 9 + 17;
  ASSERT_EQ(f.size(), footer + 29 + 8);
  EXPECT_EQ(le(f, footer + 9, 8), 40u);
  EXPECT_EQ(le(f, footer + 17, 8), offsets);
}

TEST(McapWriter, SameCallsSameBytes) {
  EXPECT_EQ(tinyFile(1 << 20), tinyFile(1 << 20));
  EXPECT_NE(tinyFile(1 << 20), tinyFile(256));
}

// zstd chunks: each Chunk says "zstd", its records decompress (libzstd) to its uncompressed size
// and CRC, and hold the same records as the uncompressed file's chunk; the data section's CRC
// (Data End) covers the compressed bytes.
TEST(McapWriter, ZstdChunksDecompressToTheSameRecords) {
  const std::string plain = tinyFile(400), packed = tinyFile(400, true);
  EXPECT_EQ(packed, tinyFile(400, true));
  auto chunks = [](const std::string& f) {
    std::vector<std::pair<std::string, std::string>> out;  // compression, uncompressed records
    for (const Record& r : records(f, 8, f.size() - 8)) {
      if (r.op == 0x0F) break;  // Data End
      if (r.op != 0x06) continue;
      const std::uint64_t size = le(f, r.body + 16, 8);
      const auto crc = static_cast<std::uint32_t>(le(f, r.body + 24, 4));
      const std::size_t clen = le(f, r.body + 28, 4);
      const std::string compression = f.substr(r.body + 32, clen);
      const std::size_t rlen = le(f, r.body + 32 + clen, 8);
      std::string recs = f.substr(r.body + 40 + clen, rlen);
      if (compression == "zstd") {
        std::string raw(size, '\0');
        const std::size_t n = ZSTD_decompress(raw.data(), raw.size(), recs.data(), recs.size());
        EXPECT_FALSE(ZSTD_isError(n));
        EXPECT_EQ(n, size);
        recs = raw;
      }
      EXPECT_EQ(recs.size(), size);
      EXPECT_EQ(zcrc(recs, 0, recs.size()), crc);
      out.emplace_back(compression, recs);
    }
    return out;
  };
  const auto a = chunks(plain), b = chunks(packed);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 1u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, "");
    EXPECT_EQ(b[i].first, "zstd");
    EXPECT_EQ(a[i].second, b[i].second);
  }
  const std::size_t data_end = le(packed, packed.size() - 8 - 20 - 9 + 9, 8) - 13;  // the footer's summary start
  EXPECT_EQ(static_cast<std::uint8_t>(packed[data_end]), 0x0F);
  EXPECT_EQ(le(packed, data_end + 9, 4), zcrc(packed, 0, data_end));
}

// `y6sim export mcap` reads the time series back from its CSV: the same numbers at the CSV's
// digits (NaN included), and a bad cell is refused at its line and column.
TEST(TimeSeriesCsv, ReadsBackWhatItWrites) {
  TimeSeries ts;
  ts.columns = {"t", "p_x", "rotor_1"};
  ts.rows = {{0.0, 1.25, std::numeric_limits<double>::quiet_NaN()}, {0.02, -3.5e-7, 812.123456789}};
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("y6sim_ts_csv_" + std::to_string(::getpid()))).string();
  writeFileAtomic(dir + "/a.csv", timeSeriesCsv(ts));
  const TimeSeries back = readTimeSeriesCsv(dir + "/a.csv");
  EXPECT_EQ(back.columns, ts.columns);
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_TRUE(std::isnan(back.rows[0][2]));
  EXPECT_EQ(back.rows[1][1], -3.5e-7);
  EXPECT_EQ(timeSeriesCsv(back), timeSeriesCsv(ts));
  writeFileAtomic(dir + "/b.csv", "t,p_x\n0,1\n0.02,x1\n");
  try {
    readTimeSeriesCsv(dir + "/b.csv");
    ADD_FAILURE() << "a bad cell was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("b.csv:3:6: not a number, got 'x1'"), std::string::npos) << e.what();
  }
  writeFileAtomic(dir + "/c.csv", "t,p_x\n0\n");
  EXPECT_THROW(readTimeSeriesCsv(dir + "/c.csv"), std::runtime_error);
  EXPECT_THROW(readTimeSeriesCsv(dir + "/none.csv"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

// The replay files' numbers (writeSignificant) are std::to_chars' to the character: random
// values over 60 decades, random bit patterns, halves, ties, round-ups to the next decade and
// the doubles nearest each power of ten.
TEST(WriteSignificant, SameTextAsToChars) {
  std::mt19937_64 g(24);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> decade(-30, 30);
  std::vector<double> xs = {0.0, -0.0, 0.5, 1.0, -1.0, 9.9999999995, 999999999.5, 1234567895.0, 1e-5, 1e22, 1e23,
                            123456789012.0, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 0.1, 0.2, 0.3};
  for (int i = 0; i < 200000; ++i) xs.push_back(u(g) * std::pow(10.0, decade(g)));
  for (int i = 0; i < 50000; ++i) {
    const std::uint64_t bits = g();
    double x = 0.0;
    std::memcpy(&x, &bits, sizeof x);
    if (std::isfinite(x)) xs.push_back(x);
  }
  for (int k = -30; k <= 30; ++k) {  // each side of every power of ten (the decade chosen without a branch)
    double x = std::pow(10.0, k);
    for (int i = 0; i < 4; ++i) x = std::nextafter(x, 0.0);
    for (int i = 0; i < 9; ++i, x = std::nextafter(x, 2 * x)) {
      xs.push_back(x);
      xs.push_back(-x);
    }
  }
  for (int m = 0; m <= 20000; ++m) {  // thousandths and their halves in [0, 1] (the replay's colours, 3 digits)
    const double x = m / 20000.0;
    xs.insert(xs.end(), {x, std::nextafter(x, 0.0), std::nextafter(x, 2.0), 0.5 * (u(g) + 1.0)});
  }
  for (long k = 1; k < 100000; k += 3) {
    xs.push_back(static_cast<double>(k) * 0.5);
    xs.push_back(static_cast<double>(k) * 0.05);
    xs.push_back(static_cast<double>(k) * 1e5 + 0.5);
  }
  int mismatches = 0;
  for (int digits = 1; digits <= 17; ++digits) {  // each of writeSignificant's forms (1 to 12), then std::to_chars's
    for (const double x : xs) {
      char a[64], b[64];
      const std::string ours(a, writeSignificant(a, x, digits));
      const std::string theirs(b, std::to_chars(b, b + sizeof b, x, std::chars_format::general, digits).ptr);
      if (ours != theirs && ++mismatches <= 5) ADD_FAILURE() << digits << " digits of " << theirs << ": " << ours;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(FlightMcap, WritesEveryTopicOncePerRow) {
  const VehicleParams vp = test::defaultVehicle();
  TimeSeries ts;
  ts.columns = {"t", "p_x", "p_y", "p_z", "p_ref_x", "p_ref_y", "p_ref_z", "roll_deg", "pitch_deg", "yaw_deg", "thrust_sp"};
  for (int i = 0; i < vp.rotorCount(); ++i) ts.columns.push_back("rotor_" + std::to_string(i + 1));
  for (int k = 0; k < 10; ++k) {
    std::vector<double> row(ts.columns.size(), 1.0);
    row[0] = 0.01 * k;
    ts.rows.push_back(row);
  }
  FlightMcapInput in;
  in.series = &ts;
  in.vehicle = &vp;
  in.reference_path = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  in.events = {{0.09, 2, "completed"}};
  const std::string f = flightMcap(in);
  EXPECT_EQ(0, std::memcmp(f.data() + f.size() - 8, kMcapMagic, 8));
  EXPECT_NE(f.find("\"child_frame_id\":\"base_link\""), std::string::npos);
  EXPECT_NE(f.find("/vehicle/model"), std::string::npos);
  EXPECT_EQ(f, flightMcap(in));
  ts.rows.clear();  // rates.log_hz: 0
  EXPECT_THROW(flightMcap(in), std::runtime_error);
}

}  // namespace
}  // namespace y6sim
