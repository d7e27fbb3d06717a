// The element of a file's list whose `id` member is `id` (patches, edges, blocks, vertices), or
// null: the lookup every file type offers, written once.
#pragma once

#include <vector>

namespace sg::io {

template <class T> const T* find_by_id(const std::vector<T>& items, int id) {
  for (const T& item : items)
    if (item.id == id) return &item;
  return nullptr;
}

} // namespace sg::io
