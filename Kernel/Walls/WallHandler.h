#pragma once
/// \file WallHandler.h
/// Owns the walls. All walls of this kernel are planes (InfiniteWall and its subclasses), so the
/// contact loop can call the plane distance inline; a new wall shape would get its own list here.

#include "Walls/InfiniteWall.h"

#include <memory>
#include <vector>

namespace janssen {

/// Owns the walls, in the order they were added (the index is the wall's number in contact lists and
/// output).
class WallHandler {
public:
    /// Takes ownership of a wall and returns a reference to it.
    template <class Wall>
    Wall& add(std::unique_ptr<Wall> wall) {
        Wall& reference = *wall;
        walls_.push_back(std::move(wall));
        return reference;
    }
    /// Constructs a wall in place: walls.emplace<InfiniteWall>("base", species, normal, origin).
    template <class Wall, class... Args>
    Wall& emplace(Args&&... args) {
        return add(std::make_unique<Wall>(std::forward<Args>(args)...));
    }

    /// The number of walls.
    std::size_t size() const { return walls_.size(); }
    /// True if there is no wall.
    bool empty() const { return walls_.empty(); }
    /// The wall with index `i` (unchecked).
    InfiniteWall& operator[](std::size_t i) { return *walls_[i]; }
    /// The wall with index `i` (unchecked).
    const InfiniteWall& operator[](std::size_t i) const { return *walls_[i]; }
    /// The wall with this name, or nullptr.
    InfiniteWall* find(const std::string& name);

    /// Removes every wall.
    void clear() { walls_.clear(); }

private:
    std::vector<std::unique_ptr<InfiniteWall>> walls_;
};

} // namespace janssen
