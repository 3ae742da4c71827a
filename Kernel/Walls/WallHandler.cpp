#include "Walls/WallHandler.h"

namespace janssen {

InfiniteWall* WallHandler::find(const std::string& name) {
    for (auto& wall : walls_) {
        if (wall->name() == name) {
            return wall.get();
        }
    }
    return nullptr;
}

} // namespace janssen
