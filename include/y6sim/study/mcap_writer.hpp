// An MCAP file writer (docs/replay.md, "The file"): the whole file is built in memory and
// returned by `finish()`, so that the caller writes it whole or not at all (writeFileAtomic).
//
// Layout: magic, Header, the data section (Schema, Channel and Message records in chunks of
// about `chunk_bytes` of records, uncompressed or zstd-compressed, each chunk followed by one Message Index record per channel in
// it; then Metadata and Attachment records), Data End (with the CRC-32 of everything before it),
// the summary section (Schemas, Channels, Statistics, Chunk Indexes, Attachment Indexes, Metadata
// Indexes), one Summary Offset record per group, Footer (summary start, summary offset start, CRC
// of the summary through the footer's second field) and the magic again. Integers are
// little-endian; CRCs are CRC-32 (zlib's crc32, computed by ISA-L's crc32_gzip_refl). Nothing of the wall clock is written: the same calls give
// byte-identical files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace y6sim {

/// The zstd level of compressed chunks (1: the fastest; the replay files' JSON shrinks about eightfold at it).
constexpr int kMcapZstdLevel = 1;

/// The eight bytes that open and close every MCAP file.
extern const char kMcapMagic[8];

class McapWriter {
 public:
  /// `profile`: the Header's profile ("" for none); `library`: the writer's name and version.
  /// `zstd`: each chunk's records compressed with zstd (level kMcapZstdLevel); else uncompressed.
  explicit McapWriter(std::string profile, std::string library, std::size_t chunk_bytes = std::size_t{1} << 20,
                      bool zstd = false);

  /// A schema (encoding "jsonschema", data its JSON text); returns its id (1, 2, ...).
  std::uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  /// A channel on `topic` with messages in `message_encoding` ("json"); returns its id (1, 2, ...).
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                           const std::vector<std::pair<std::string, std::string>>& metadata = {});
  /// One message; log times must not decrease per channel (the Message Indexes list them in order).
  void addMessage(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                  const std::string& data);
  /// Where beginMessage's data goes, straight into the open chunk: room(n) makes room for n
  /// bytes and returns where they go, advance(end) keeps what was written up to end. No call
  /// per append: the file's buffer grows a block at a time (docs/replay.md).
  class Data {
   public:
    char* room(std::size_t n) {
      if (static_cast<std::size_t>(end_ - p_) < n) grow(n);
      return p_;
    }
    void advance(char* end) { p_ = end; }
    void append(const char* s, std::size_t n) {
      std::memcpy(room(n), s, n);
      p_ += n;
    }
    void append(const std::string& s) { append(s.data(), s.size()); }
    template <std::size_t N>
    void append(const char (&s)[N]) { append(s, N - 1); }  // a literal: its length known

   private:
    friend class McapWriter;
    explicit Data(McapWriter& w) : w_(w) {}
    void grow(std::size_t n);
    McapWriter& w_;
    char* p_ = nullptr;
    char* end_ = nullptr;
  };
  /// The same without a copy of the data: write the message's data through the returned Data,
  /// then call endMessage() before any other call of the writer.
  Data& beginMessage(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns);
  void endMessage();
  /// Room for a file of about `bytes` (saves the copies of a growing buffer; optional).
  void reserve(std::size_t bytes);
  /// Chunks closed so far.
  std::size_t chunksWritten() const { return chunks_.size(); }
  /// Bytes written so far (the file and the open chunk).
  std::size_t bytesSoFar() const { return out_.size() - slack_; }
  /// A Metadata record (written after the last chunk), keys in the given order.
  void addMetadata(const std::string& name, const std::vector<std::pair<std::string, std::string>>& entries);
  /// An Attachment record (written after the last chunk).
  void addAttachment(const std::string& name, const std::string& media_type, std::uint64_t log_time_ns,
                     const std::string& data);

  /// Closes the file and returns its bytes; the writer is spent afterwards.
  std::string finish();

 private:
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length, index_length, records_size, compressed_size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void flushChunk();
  void openChunk();
  std::size_t chunkHeaderSize() const;
  void crcDataTo(std::size_t end);  ///< extends data_crc_ over out_[data_crc_at_, end)

  void trimSlack();  ///< out_ cut to the file so far (before any write other than a message's)

  std::string out_;                 ///< the file so far, then slack_ bytes of room for messages
  std::size_t slack_ = 0;
  Data data_{*this};                ///< the open message's (beginMessage)
  bool chunk_open_ = false;         ///< a chunk's records are being written into out_
  std::size_t chunk_at_ = 0;        ///< the open chunk's offset in out_ (its fields, set at flushChunk)
  std::size_t records_at_ = 0;      ///< where its records start in out_
  std::uint32_t records_crc_ = 0;   ///< CRC-32 of its records in out_[records_at_, records_crc_at_)
  std::size_t records_crc_at_ = 0;
  std::size_t chunk_bytes_;
  bool zstd_ = false;
  std::string compressed_;          ///< a zstd chunk's records (reused)
  bool chunk_has_messages_ = false;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  ///< per channel (id - 1): (time, offset)
  std::vector<std::string> schemas_, channels_;  ///< record bodies, for the summary
  std::vector<std::uint32_t> sequence_;          ///< next sequence number per channel (index id - 1)
  std::vector<std::uint64_t> channel_counts_;    ///< messages per channel (id - 1)
  std::vector<ChunkIndex> chunks_;
  std::vector<std::string> metadata_, attachments_;  ///< record bodies, written at finish
  std::vector<std::string> metadata_names_;
  struct AttachmentInfo { std::string name, media_type; std::uint64_t log_time_ns, size; };
  std::vector<AttachmentInfo> attachment_infos_;
  std::uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
  bool finished_ = false;
  std::size_t open_message_ = 0;  ///< offset in the open chunk's records of the message beginMessage opened (+1; 0: none)
  std::uint16_t open_channel_ = 0;
  std::uint64_t open_time_ns_ = 0;
  std::uint32_t data_crc_ = 0;    ///< CRC-32 of out_[0, data_crc_at_)
  std::size_t data_crc_at_ = 0;
};

}  // namespace y6sim
