#ifndef PROXIMA_MODELS_PARALLEL_FOR_H_
#define PROXIMA_MODELS_PARALLEL_FOR_H_

#include <cstddef>
#include <functional>

namespace proxima {

/// Calls work(i) for every i in [0, count), each once, on `threads` workers
/// (0: one per hardware thread; never more than count) that take the next
/// index as they finish; the calling thread is one of them. `work` must not
/// throw (catch and record inside it).
void ParallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& work);

}  // namespace proxima

#endif  // PROXIMA_MODELS_PARALLEL_FOR_H_
