#include "mpi_job.h"

#include <fmt/format.h>

#include <cstdlib>
#include <cstring>
#ifdef VISCACHE_HAVE_MPI
#include <mpi.h>
#endif

#include "viscache/cache/persistence.h"
#include "viscache/util/error.h"

namespace viscache::cli {

std::unique_ptr<VisibilityCache> shareCache(const MpiJob& job,
                                            std::unique_ptr<VisibilityCache> cache,
                                            const Scene& scene) {
    // The cache file's bytes, held in memory: its checks travel with it, and no rank
    // writes or reads a file of the cache's size.
    LargeArray<char> bytes;
    if (job.rank() == 0) bytes = cacheToBytes(*cache, scene);
    job.broadcast(bytes);
    if (job.rank() == 0) return cache;
    return cacheFromBytes(bytes.data(), bytes.size(), "the cache rank 0 sent", scene);
}

bool startedByMpirun() {
    // OpenMPI's launcher (and PMIx, which it uses) set these for every rank.
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK"})
        if (const char* v = std::getenv(name); v && *v) return true;
    return false;
}

#ifdef VISCACHE_HAVE_MPI

namespace {

/// MPI has no 128-bit integer: the sums travel as 16-byte blocks, added by this operation.
void addFixedSums(void* in, void* inout, int* count, MPI_Datatype*) {
    const char* a = static_cast<const char*>(in);
    char* b = static_cast<char*>(inout);
    for (int i = 0; i < *count; ++i) {
        // MPI's buffers need not be 16-byte aligned.
        FixedSum x, y;
        std::memcpy(&x, a + 16 * size_t(i), 16);
        std::memcpy(&y, b + 16 * size_t(i), 16);
        y += x;
        std::memcpy(b + 16 * size_t(i), &y, 16);
    }
}

void check(int status, const char* what) {
    if (status != MPI_SUCCESS) throw Error(std::string("MPI: ") + what + " failed");
}

/// Reduces `count` elements in pieces MPI's int counts can name.
template <typename F>
void inPieces(size_t count, F&& f) {
    constexpr size_t kPiece = size_t(1) << 28;
    for (size_t begin = 0; begin < count; begin += kPiece)
        f(begin, std::min(kPiece, count - begin));
}

}  // namespace

MpiJob::MpiJob() {
    if (!startedByMpirun()) return;
    int provided = 0;
    // Only this thread calls MPI; oneTBB's workers never do.
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    m_initialised = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &m_size);
}

MpiJob::~MpiJob() {
    if (m_initialised) MPI_Finalize();
}

void MpiJob::reduceFilm(Film& film) const {
    if (!distributed()) return;
    MPI_Datatype fixed;
    MPI_Type_contiguous(16, MPI_BYTE, &fixed);
    MPI_Type_commit(&fixed);
    MPI_Op add;
    MPI_Op_create(&addFixedSums, 1, &add);
    auto reduce = [&](void* data, MPI_Datatype type, MPI_Op op, size_t elementBytes, size_t count) {
        inPieces(count, [&](size_t begin, size_t n) {
            char* p = static_cast<char*>(data) + begin * elementBytes;
            check(m_rank == 0 ? MPI_Reduce(MPI_IN_PLACE, p, int(n), type, op, 0, MPI_COMM_WORLD)
                              : MPI_Reduce(p, nullptr, int(n), type, op, 0, MPI_COMM_WORLD),
                  "reducing the films");
        });
    };
    const size_t pixels = film.pixelCount();
    reduce(film.colourSums(), fixed, add, 16, 3 * pixels);
    reduce(film.weightSums(), fixed, add, 16, pixels);
    reduce(film.sampleCounts(), MPI_UINT32_T, MPI_SUM, 4, pixels);
    MPI_Op_free(&add);
    MPI_Type_free(&fixed);
}

void MpiJob::broadcast(LargeArray<char>& bytes) const {
    if (!distributed()) return;
    uint64_t size = bytes.size();
    check(MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "broadcasting a size");
    if (rank() > 0) bytes = LargeArray<char>(size);
    inPieces(size, [&](size_t begin, size_t n) {
        check(MPI_Bcast(bytes.data() + begin, int(n), MPI_BYTE, 0, MPI_COMM_WORLD), "broadcasting");
    });
}

bool MpiJob::anyRank(bool value) const {
    if (!distributed()) return value;
    int mine = value ? 1 : 0, any = mine;
    check(MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD), "MPI_Allreduce");
    return any != 0;
}

void MpiJob::barrier() const {
    if (distributed()) check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
}

MpiJob::PassCounter::PassCounter(const MpiJob& job, int end) : m_end(end) {
    if (!job.distributed()) return;
    MPI_Win window;
    check(MPI_Win_allocate(job.rank() == 0 ? MPI_Aint(sizeof(int64_t)) : 0, sizeof(int64_t),
                           MPI_INFO_NULL, MPI_COMM_WORLD, &m_value, &window),
          "MPI_Win_allocate");
    if (job.rank() == 0) {
        MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, window);
        *m_value = 0;
        MPI_Win_unlock(0, window);
    }
    m_window = new MPI_Win(window);
    MPI_Barrier(MPI_COMM_WORLD);  // the counter is 0 before anyone draws
}

MpiJob::PassCounter::~PassCounter() {
    if (!m_window) return;
    MPI_Win* window = static_cast<MPI_Win*>(m_window);
    MPI_Win_free(window);
    delete window;
}

int MpiJob::PassCounter::next() {
    int64_t taken = 0;
    if (m_window) {
        const int64_t one = 1;
        MPI_Win window = *static_cast<MPI_Win*>(m_window);
        check(MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, window), "MPI_Win_lock");
        check(MPI_Fetch_and_op(&one, &taken, MPI_INT64_T, 0, 0, MPI_SUM, window), "MPI_Fetch_and_op");
        check(MPI_Win_unlock(0, window), "MPI_Win_unlock");
    } else {
        taken = m_local++;
    }
    return m_end > 0 && taken >= m_end ? -1 : int(taken);
}

void MpiJob::abort(int status) const {
    if (m_initialised) MPI_Abort(MPI_COMM_WORLD, status);
    std::exit(status);
}

#else  // a build without MPI: a job of one

MpiJob::MpiJob() {
    if (startedByMpirun())
        throw Error(
            "this viscache was built without MPI (-DVISCACHE_MPI=OFF): run it without mpirun");
}
MpiJob::~MpiJob() = default;
void MpiJob::reduceFilm(Film&) const {}
void MpiJob::broadcast(LargeArray<char>&) const {}
bool MpiJob::anyRank(bool value) const { return value; }
void MpiJob::barrier() const {}
MpiJob::PassCounter::PassCounter(const MpiJob&, int end) : m_end(end) {}
MpiJob::PassCounter::~PassCounter() = default;
int MpiJob::PassCounter::next() { return m_end > 0 && m_local >= m_end ? -1 : m_local++; }
void MpiJob::abort(int status) const { std::exit(status); }

#endif

}  // namespace viscache::cli
