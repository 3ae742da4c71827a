#pragma once
/// \file WallHandler.h
/// Owns the walls. All walls of this kernel are planes (InfiniteWall and its subclasses), so the
/// contact loop can call the plane distance inline; a new wall shape would get its own list here.

#include "Walls/InfiniteWall.h"

#include <memory>
#include <vector>

namespace janssen {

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

    std::size_t size() const { return walls_.size(); }
    bool empty() const { return walls_.empty(); }
    InfiniteWall& operator[](std::size_t i) { return *walls_[i]; }
    const InfiniteWall& operator[](std::size_t i) const { return *walls_[i]; }
    /// The wall with this name, or nullptr.
    InfiniteWall* find(const std::string& name);

    void clear() { walls_.clear(); }

private:
    std::vector<std::unique_ptr<InfiniteWall>> walls_;
};

} // namespace janssen
