#pragma once
// `mpirun -np N viscache render ...` (docs/distributed.md): this process's place in an MPI
// job, and what the ranks exchange. Without MPI (a build with -DVISCACHE_MPI=OFF, or a
// process not started by mpirun) it is a job of one and nothing is exchanged.

#include <cstdint>
#include <memory>
#include <string>

#include "viscache/cache/visibility_cache.h"
#include "viscache/render/film.h"
#include "viscache/scene/scene.h"
#include "viscache/util/large_array.h"

namespace viscache::cli {

class MpiJob {
public:
    /// Joins the job mpirun started this process in (MPI_Init), or makes a job of one when
    /// none did, so a plain `viscache render` never touches MPI.
    MpiJob();
    /// Leaves the job (MPI_Finalize).
    ~MpiJob();
    MpiJob(const MpiJob&) = delete;
    MpiJob& operator=(const MpiJob&) = delete;

    int rank() const { return m_rank; }
    int size() const { return m_size; }
    bool distributed() const { return m_size > 1; }

    /// Adds every rank's film into rank 0's (exactly: Film's sums are fixed point).
    void reduceFilm(Film& film) const;
    /// Rank 0's `bytes` on every rank.
    void broadcast(LargeArray<char>& bytes) const;
    /// True on every rank where `value` is true on any (an interruption, say).
    bool anyRank(bool value) const;
    /// Waits for every rank.
    void barrier() const;
    /// A counter on rank 0 that every rank draws pass indices from (one-sided MPI: no rank
    /// waits for another), 0, 1, 2, ... up to `end` (exclusive; 0: no end), then -1. Made
    /// and freed by every rank together (collective).
    class PassCounter {
    public:
        PassCounter(const MpiJob& job, int end);
        ~PassCounter();
        PassCounter(const PassCounter&) = delete;
        PassCounter& operator=(const PassCounter&) = delete;
        int next();

    private:
        int m_end;
        int m_local = 0;  // a job of one counts here
        void* m_window = nullptr;
        int64_t* m_value = nullptr;
    };

    /// Ends the whole job with `status` (a rank's error: the others would wait forever).
    [[noreturn]] void abort(int status) const;

private:
    int m_rank = 0, m_size = 1;
    bool m_initialised = false;
};

/// The cache on rank 0 on every rank of `job`, in the cache file format, sent in memory
/// (each rank reads it as it would read a saved cache: the file's checks hold across the
/// job too); `cache` is null on the other ranks. Returns `cache` itself on rank 0.
std::unique_ptr<VisibilityCache> shareCache(const MpiJob& job,
                                            std::unique_ptr<VisibilityCache> cache,
                                            const Scene& scene);

/// True when this process was started by mpirun (its environment says so).
bool startedByMpirun();

}  // namespace viscache::cli
