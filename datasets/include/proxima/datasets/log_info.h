#ifndef PROXIMA_DATASETS_LOG_INFO_H_
#define PROXIMA_DATASETS_LOG_INFO_H_

#include <string>

namespace proxima {

struct LogInfoOptions {
  bool all_topics = false;  ///< also the subscribed ULog topics without data
  bool messages = false;    ///< the ULog's logged text messages
};

/// What a log holds, as `proxima info` prints it: for a PX4 ULog the
/// vehicle, time, dropouts, problems, topics with their rates and the key
/// parameters; for a v1 CSV its rows, rate, columns and metadata. Throws
/// InputError for a malformed file.
std::string LogInfoReport(const std::string& path, const LogInfoOptions& options = {});

}  // namespace proxima

#endif  // PROXIMA_DATASETS_LOG_INFO_H_
