#pragma once
// A process-wide cache of shared objects held weakly: an entry lives while someone holds it.
// Decoded images and their MIP maps are shared this way by every texture that uses them.

#include <map>
#include <memory>
#include <mutex>

namespace viscache {

/// Objects of type T by key; thread-safe.
template <typename Key, typename T>
class WeakCache {
public:
    /// The live object for `key`, or the one `make()` returns (a shared_ptr<const T>), stored.
    /// `make` runs outside the lock, so a slow one (decoding a large image) does not stall
    /// other threads; two threads racing on one key may both make it, and the first stored
    /// wins.
    template <typename Make>
    std::shared_ptr<const T> get(const Key& key, Make make) {
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            if (auto it = m_entries.find(key); it != m_entries.end())
                if (auto existing = it->second.lock()) return existing;
        }
        std::shared_ptr<const T> made = make();
        std::lock_guard<std::mutex> lock(m_mutex);
        auto& slot = m_entries[key];
        if (auto existing = slot.lock()) return existing;
        slot = made;
        return made;
    }

private:
    std::mutex m_mutex;
    std::map<Key, std::weak_ptr<const T>> m_entries;
};

}  // namespace viscache
