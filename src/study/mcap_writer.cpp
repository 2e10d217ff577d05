// The MCAP writer (include/y6sim/study/mcap_writer.hpp, docs/replay.md "The file").
#include "y6sim/study/mcap_writer.hpp"

#include <isa-l/crc.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace y6sim {

const char kMcapMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

namespace {

enum Opcode : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kAttachment = 0x09, kAttachmentIndex = 0x0A, kStatistics = 0x0B,
  kMetadata = 0x0C, kMetadataIndex = 0x0D, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

/// v as sizeof(T) little-endian bytes at p (one store where the machine is little-endian).
template <typename T>
char* storeLE(char* p, T v) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  std::memcpy(p, &v, sizeof(T));
#else
  for (std::size_t i = 0; i < sizeof(T); ++i) p[i] = static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF);
#endif
  return p + sizeof(T);
}
void put8(std::string& b, std::uint8_t v) { b.push_back(static_cast<char>(v)); }
template <typename T>
void putLE(std::string& b, T v) {
  char bytes[sizeof(T)];
  b.append(bytes, static_cast<std::size_t>(storeLE(bytes, v) - bytes));
}
void put16(std::string& b, std::uint16_t v) { putLE(b, v); }
void put32(std::string& b, std::uint32_t v) { putLE(b, v); }
void put64(std::string& b, std::uint64_t v) { putLE(b, v); }
void putString(std::string& b, const std::string& s) {
  put32(b, static_cast<std::uint32_t>(s.size()));
  b += s;
}
void putStringMap(std::string& b, const std::vector<std::pair<std::string, std::string>>& m) {
  std::string body;
  for (const auto& [k, v] : m) {
    putString(body, k);
    putString(body, v);
  }
  putString(b, body);
}
/// One record: opcode, u64 length, body.
void putRecord(std::string& b, Opcode op, const std::string& body) {
  put8(b, op);
  put64(b, body.size());
  b += body;
}
/// CRC-32 (MCAP's: zlib's polynomial, reflected, initial and final XOR 0xFFFFFFFF) of data[0, n)
/// extending `c`, the CRC of what comes before (0 for none): ISA-L's crc32_gzip_refl.
std::uint32_t crcOf(std::uint32_t c, const char* data, std::size_t n) {
  return crc32_gzip_refl(c, reinterpret_cast<const unsigned char*>(data), n);
}
std::uint32_t crc(const std::string& s, std::size_t from = 0, std::size_t to = std::string::npos) {
  if (to == std::string::npos) to = s.size();
  return crcOf(0, s.data() + from, to - from);
}

}  // namespace

McapWriter::McapWriter(std::string profile, std::string library, std::size_t chunk_bytes, bool zstd)
    : chunk_bytes_(chunk_bytes), zstd_(zstd) {
  out_.append(kMcapMagic, sizeof(kMcapMagic));
  std::string body;
  putString(body, profile);
  putString(body, library);
  putRecord(out_, kHeader, body);
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (schemas_.size() >= 0xFFFE) throw std::runtime_error("MCAP: too many schemas");
  trimSlack();
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  std::string body;
  put16(body, id);
  putString(body, name);
  putString(body, encoding);
  putString(body, data);
  openChunk();
  putRecord(out_, kSchema, body);
  schemas_.push_back(body);
  return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                     const std::vector<std::pair<std::string, std::string>>& metadata) {
  if (channels_.size() >= 0xFFFE) throw std::runtime_error("MCAP: too many channels");
  trimSlack();
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  std::string body;
  put16(body, id);
  put16(body, schema_id);
  putString(body, topic);
  putString(body, message_encoding);
  putStringMap(body, metadata);
  openChunk();
  putRecord(out_, kChannel, body);
  channels_.push_back(body);
  sequence_.push_back(0);
  chunk_index_.emplace_back();
  channel_counts_.push_back(0);
  return id;
}

void McapWriter::addMessage(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                            const std::string& data) {
  beginMessage(channel_id, log_time_ns, publish_time_ns).append(data);
  endMessage();
}

namespace {
/// Bytes added to the file's buffer at a time while messages are written (each block zeroed
/// once by std::string::resize, then written over; a message never waits on a call per append).
constexpr std::size_t kGrowBytes = std::size_t{16} << 10;
/// The open chunk's CRC is extended over its last messages when they reach this many bytes.
constexpr std::size_t kCrcStepBytes = std::size_t{16} << 10;
}  // namespace

void McapWriter::Data::grow(std::size_t n) {
  std::string& out = w_.out_;
  const std::size_t at = static_cast<std::size_t>(p_ - out.data());
  out.resize(out.size() + std::max(n, kGrowBytes));
  p_ = out.data() + at;
  end_ = out.data() + out.size();
}

void McapWriter::trimSlack() {
  out_.resize(out_.size() - slack_);
  slack_ = 0;
}

void McapWriter::reserve(std::size_t bytes) { out_.reserve(bytes); }

McapWriter::Data& McapWriter::beginMessage(std::uint16_t channel_id, std::uint64_t log_time_ns,
                                           std::uint64_t publish_time_ns) {
  if (channel_id == 0 || channel_id > channels_.size()) throw std::runtime_error("MCAP: unknown channel");
  if (open_message_) throw std::logic_error("McapWriter::beginMessage: the previous message is still open");
  if (!chunk_open_) {
    trimSlack();
    openChunk();
  }
  const std::size_t at = out_.size() - slack_;
  open_message_ = at - records_at_ + 1;
  open_channel_ = channel_id;
  open_time_ns_ = log_time_ns;
  data_.p_ = out_.data() + at;
  data_.end_ = out_.data() + out_.size();
  char* p = data_.room(1 + 8 + 2 + 4 + 8 + 8);
  *p++ = static_cast<char>(kMessage);
  p = storeLE<std::uint64_t>(p, 0);  // the length, set by endMessage
  p = storeLE(p, channel_id);
  p = storeLE(p, sequence_[channel_id - 1u]++);
  p = storeLE(p, log_time_ns);
  p = storeLE(p, publish_time_ns);
  data_.advance(p);
  return data_;
}

void McapWriter::endMessage() {
  if (!open_message_) throw std::logic_error("McapWriter::endMessage without beginMessage");
  const std::size_t end = static_cast<std::size_t>(data_.p_ - out_.data());
  slack_ = out_.size() - end;
  const std::uint64_t offset = open_message_ - 1;
  open_message_ = 0;
  const std::uint64_t length = end - records_at_ - offset - 9;
  for (std::size_t i = 0; i < 8; ++i) out_[records_at_ + offset + 1 + i] = static_cast<char>((length >> (8 * i)) & 0xFF);
  if (end - records_crc_at_ >= kCrcStepBytes) {  // the chunk's CRC over what is still in the cache
    records_crc_ = crcOf(records_crc_, out_.data() + records_crc_at_, end - records_crc_at_);
    records_crc_at_ = end;
  }
  const std::uint64_t log_time_ns = open_time_ns_;
  chunk_index_[open_channel_ - 1u].emplace_back(log_time_ns, offset);
  if (!chunk_has_messages_ || log_time_ns < chunk_start_ns_) chunk_start_ns_ = log_time_ns;
  if (!chunk_has_messages_ || log_time_ns > chunk_end_ns_) chunk_end_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns < start_ns_) start_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > end_ns_) end_ns_ = log_time_ns;
  chunk_has_messages_ = true;
  ++message_count_;
  ++channel_counts_[open_channel_ - 1u];
  if (end - records_at_ >= chunk_bytes_) flushChunk();
}

std::size_t McapWriter::chunkHeaderSize() const { return 9 + 8 + 8 + 8 + 4 + 4 + (zstd_ ? 4 : 0) + 8; }

void McapWriter::openChunk() {
  if (chunk_open_) return;
  chunk_open_ = true;
  chunk_at_ = out_.size();
  out_.append(chunkHeaderSize(), '\0');  // set by flushChunk
  records_at_ = out_.size();
  records_crc_ = 0;
  records_crc_at_ = records_at_;
}

void McapWriter::crcDataTo(std::size_t end) {
  data_crc_ = crcOf(data_crc_, out_.data() + data_crc_at_, end - data_crc_at_);
  data_crc_at_ = end;
}

void McapWriter::flushChunk() {
  if (!chunk_open_) return;
  trimSlack();
  // The records were written in place after room for the chunk's fields: the fields now, the
  // records compressed in place with zstd.
  ChunkIndex ci{};
  ci.start_ns = chunk_has_messages_ ? chunk_start_ns_ : 0;
  ci.end_ns = chunk_has_messages_ ? chunk_end_ns_ : 0;
  ci.offset = chunk_at_;
  ci.records_size = out_.size() - records_at_;
  const std::uint32_t records_crc = crcOf(records_crc_, out_.data() + records_crc_at_, out_.size() - records_crc_at_);
  if (zstd_) {
    compressed_.resize(ZSTD_compressBound(ci.records_size));
    const std::size_t n =
        ZSTD_compress(compressed_.data(), compressed_.size(), out_.data() + records_at_, ci.records_size, kMcapZstdLevel);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("MCAP: zstd: ") + ZSTD_getErrorName(n));
    out_.resize(records_at_);
    out_.append(compressed_.data(), n);
  }
  ci.compressed_size = out_.size() - records_at_;
  std::string head;
  put8(head, kChunk);
  put64(head, chunkHeaderSize() - 9 + ci.compressed_size);
  put64(head, ci.start_ns);
  put64(head, ci.end_ns);
  put64(head, ci.records_size);  // uncompressed size
  put32(head, records_crc);      // uncompressed CRC
  putString(head, zstd_ ? "zstd" : "");  // compression
  put64(head, ci.compressed_size);
  out_.replace(chunk_at_, head.size(), head);
  // The data section's CRC: through the fields, then (uncompressed) combined with the records'
  // own instead of a second pass; compressed records are covered by the next crcDataTo.
  crcDataTo(records_at_);
  if (!zstd_) {
    data_crc_ = static_cast<std::uint32_t>(crc32_combine(data_crc_, records_crc, static_cast<z_off_t>(ci.records_size)));
    data_crc_at_ = out_.size();
  }
  ci.length = out_.size() - ci.offset;
  const std::uint64_t index_start = out_.size();
  for (std::size_t c = 0; c < chunk_index_.size(); ++c) {  // channel order, the channels with messages in the chunk
    const auto& entries = chunk_index_[c];
    if (entries.empty()) continue;
    const auto channel = static_cast<std::uint16_t>(c + 1);
    ci.index_offsets[channel] = out_.size();
    std::string idx(2 + 4 + 16 * entries.size(), '\0');
    char* p = storeLE(storeLE(&idx[0], channel), static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) p = storeLE(storeLE(p, t), off);
    putRecord(out_, kMessageIndex, idx);
  }
  ci.index_length = out_.size() - index_start;
  chunks_.push_back(std::move(ci));
  chunk_open_ = false;
  for (auto& entries : chunk_index_) entries.clear();
  chunk_has_messages_ = false;
}

void McapWriter::addMetadata(const std::string& name, const std::vector<std::pair<std::string, std::string>>& entries) {
  std::string body;
  putString(body, name);
  putStringMap(body, entries);
  metadata_.push_back(body);
  metadata_names_.push_back(name);
}

void McapWriter::addAttachment(const std::string& name, const std::string& media_type, std::uint64_t log_time_ns,
                               const std::string& data) {
  std::string body;
  put64(body, log_time_ns);
  put64(body, log_time_ns);  // create time: the log time (no wall clock in the file)
  putString(body, name);
  putString(body, media_type);
  put64(body, data.size());
  body += data;
  put32(body, crc(body));  // CRC of every field before it
  attachments_.push_back(body);
  attachment_infos_.push_back({name, media_type, log_time_ns, data.size()});
}

std::string McapWriter::finish() {
  if (finished_) throw std::logic_error("McapWriter::finish called twice");
  if (open_message_) throw std::logic_error("McapWriter::finish: a message is still open");
  finished_ = true;
  trimSlack();
  flushChunk();
  std::vector<std::pair<std::uint64_t, std::uint64_t>> attachment_at, metadata_at;  // offset, length
  for (const auto& a : attachments_) {
    const std::uint64_t at = out_.size();
    putRecord(out_, kAttachment, a);
    attachment_at.emplace_back(at, out_.size() - at);
  }
  for (const auto& m : metadata_) {
    const std::uint64_t at = out_.size();
    putRecord(out_, kMetadata, m);
    metadata_at.emplace_back(at, out_.size() - at);
  }
  {
    std::string body;
    crcDataTo(out_.size());
    put32(body, data_crc_);  // the data section's CRC: every byte before Data End
    putRecord(out_, kDataEnd, body);
  }

  // Summary: one group per record kind, each listed in a Summary Offset record.
  const std::uint64_t summary_start = out_.size();
  std::vector<std::pair<Opcode, std::pair<std::uint64_t, std::uint64_t>>> groups;
  auto group = [&](Opcode op, const std::vector<std::string>& bodies) {
    if (bodies.empty()) return;
    const std::uint64_t at = out_.size();
    for (const auto& b : bodies) putRecord(out_, op, b);
    groups.push_back({op, {at, out_.size() - at}});
  };
  group(kSchema, schemas_);
  group(kChannel, channels_);
  {
    std::string s;
    put64(s, message_count_);
    put16(s, static_cast<std::uint16_t>(schemas_.size()));
    put32(s, static_cast<std::uint32_t>(channels_.size()));
    put32(s, static_cast<std::uint32_t>(attachments_.size()));
    put32(s, static_cast<std::uint32_t>(metadata_.size()));
    put32(s, static_cast<std::uint32_t>(chunks_.size()));
    put64(s, start_ns_);
    put64(s, end_ns_);
    std::string counts;
    for (std::size_t c = 0; c < channel_counts_.size(); ++c) {  // the channels with messages
      if (channel_counts_[c] == 0) continue;
      put16(counts, static_cast<std::uint16_t>(c + 1));
      put64(counts, channel_counts_[c]);
    }
    putString(s, counts);
    group(kStatistics, {s});
  }
  std::vector<std::string> chunk_indexes;
  for (const auto& ci : chunks_) {
    std::string b;
    put64(b, ci.start_ns);
    put64(b, ci.end_ns);
    put64(b, ci.offset);
    put64(b, ci.length);
    std::string offsets;
    for (const auto& [channel, at] : ci.index_offsets) {
      put16(offsets, channel);
      put64(offsets, at);
    }
    putString(b, offsets);
    put64(b, ci.index_length);
    putString(b, zstd_ ? "zstd" : "");  // compression
    put64(b, ci.compressed_size);
    put64(b, ci.records_size);  // uncompressed size
    chunk_indexes.push_back(b);
  }
  group(kChunkIndex, chunk_indexes);
  std::vector<std::string> attachment_indexes;
  for (std::size_t i = 0; i < attachments_.size(); ++i) {
    std::string b;
    put64(b, attachment_at[i].first);
    put64(b, attachment_at[i].second);
    put64(b, attachment_infos_[i].log_time_ns);
    put64(b, attachment_infos_[i].log_time_ns);
    put64(b, attachment_infos_[i].size);
    putString(b, attachment_infos_[i].name);
    putString(b, attachment_infos_[i].media_type);
    attachment_indexes.push_back(b);
  }
  group(kAttachmentIndex, attachment_indexes);
  std::vector<std::string> metadata_indexes;
  for (std::size_t i = 0; i < metadata_.size(); ++i) {
    std::string b;
    put64(b, metadata_at[i].first);
    put64(b, metadata_at[i].second);
    putString(b, metadata_names_[i]);
    metadata_indexes.push_back(b);
  }
  group(kMetadataIndex, metadata_indexes);

  const std::uint64_t summary_offset_start = out_.size();
  for (const auto& [op, span] : groups) {
    std::string b;
    put8(b, op);
    put64(b, span.first);
    put64(b, span.second);
    putRecord(out_, kSummaryOffset, b);
  }
  // Footer: its CRC covers the summary start through the footer's summary_offset_start field.
  put8(out_, kFooter);
  put64(out_, 8 + 8 + 4);
  put64(out_, summary_start);
  put64(out_, summary_offset_start);
  put32(out_, crc(out_, summary_start));
  out_.append(kMcapMagic, sizeof(kMcapMagic));
  return std::move(out_);
}

}  // namespace y6sim
