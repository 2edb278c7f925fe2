#pragma once
// What storm dataset writes, for the verbs that check a dataset written by shards (storm slurm).
#include <string>
#include <vector>

namespace storm::cli {

struct DatasetSequence {
  std::string split;   // train | val | test
  std::string folder;  // <scenario name>-s<seed>, under <out>/<split>/
};

/// The recipe's sequences in its order (entry e belongs to shard e mod N); throws InputError /
/// ScenarioError on a bad recipe, with file:line.
std::vector<DatasetSequence> dataset_sequences(const std::string& recipe_file);

}  // namespace storm::cli
