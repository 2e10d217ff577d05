// JSON files that y6sim reads back (run JSONs, manifests), parsed with nlohmann's parser within
// the bounds of run_file.hpp: a regular file of at most kRunFileMaxBytes (checked before and
// while reading), nested at most kRunFileMaxDepth deep, at most kRunFileMaxValues values, lists
// of at most kRunFileMaxEntries, objects of at most kRunFileMaxKeys keys, no key twice in one
// object (checked in a first pass that builds nothing). The one reader of merge's, check's,
// --resume's and rerun's inputs (tests/fuzz/fuzz_run_file.cpp fuzzes it).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace y6sim {

/// The file's JSON (key order kept); std::runtime_error "PATH: not a complete y6sim WHAT: why".
nlohmann::ordered_json readJsonFile(const std::string& path, const std::string& what);

/// What merge and rerun read of a batch folder's manifest.json.
struct ManifestFile {
  bool has_reproduce = false;   ///< a `reproduce` object (compare, sweep, merge of this version)
  nlohmann::ordered_json reproduce;  ///< that object
  std::string invocation_json = "null";  ///< the `invocation` object, one line
  std::string shard;            ///< invocation.shard ("" : the whole batch)
};
/// readJsonFile(path, "manifest") checked for the types merge and rerun rely on: an object;
/// `reproduce` an object when present, `invocation` an object or null, its `shard` a string or null.
ManifestFile readManifestFile(const std::string& path);

}  // namespace y6sim
