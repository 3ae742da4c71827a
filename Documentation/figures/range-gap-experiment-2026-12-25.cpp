// Two threads pinned to cores 0 and 1 kick adjacent halves of the same arrays (or halves with a
// gap of G bytes between them), meeting at a spin barrier after each step, as the two-thread
// kick does. Prints ns per step for each gap, alternated.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <pthread.h>
#include <sched.h>
#include <thread>
#include <vector>

struct V {
    double x, y, z;
};
static void pin(int core) {
    cpu_set_t s;
    CPU_ZERO(&s);
    CPU_SET(core, &s);
    pthread_setaffinity_np(pthread_self(), sizeof s, &s);
}

int main(int argc, char** argv) {
    const std::size_t n = argc > 1 ? std::atoi(argv[1]) : 3200;
    const int steps = 20000;
    std::vector<std::size_t> gaps = {0, 4096 / 24 + 1, 0, 4096 / 24 + 1, 0, 4096 / 24 + 1};
    for (std::size_t gapElements : gaps) {
        const std::size_t total = n + gapElements;
        std::vector<V> pos(total), vel(total), frc(total), om(total), tq(total);
        for (std::size_t i = 0; i < total; ++i) {
            pos[i] = {1.0 * i, 0, 0};
            vel[i] = {0, 0, 0};
            frc[i] = {1, 2, 3};
            om[i] = {0, 0, 0};
            tq[i] = {1, 1, 1};
        }
        const std::size_t split = (n / 2) / 64 * 64;
        alignas(64) std::atomic<int> arrived{0};
        alignas(64) std::atomic<int> generation{0};
        auto work = [&](int team) {
            pin(team);
            const std::size_t begin = team == 0 ? 0 : split + gapElements;
            const std::size_t end = team == 0 ? split : total;
            double t0 = 0;
            for (int s = 0; s < steps; ++s) {
                for (std::size_t i = begin; i < end; ++i) {
                    vel[i].x += 1e-6 * frc[i].x;
                    vel[i].y += 1e-6 * frc[i].y;
                    vel[i].z += 1e-6 * frc[i].z;
                    pos[i].x += 1e-6 * vel[i].x;
                    pos[i].y += 1e-6 * vel[i].y;
                    pos[i].z += 1e-6 * vel[i].z;
                    om[i].x += 1e-6 * tq[i].x;
                    om[i].y += 1e-6 * tq[i].y;
                    om[i].z += 1e-6 * tq[i].z;
                    frc[i].z = -9.81;
                    tq[i].x = 0;
                }
                const int g = generation.load(std::memory_order_acquire);
                if (arrived.fetch_add(1) == 1) {
                    arrived.store(0);
                    generation.store(g + 1, std::memory_order_release);
                } else {
                    while (generation.load(std::memory_order_acquire) == g) {
                    }
                }
            }
            (void)t0;
        };
        const auto start = std::chrono::steady_clock::now();
        std::thread other(work, 1);
        work(0);
        other.join();
        const double ns =
            std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
            steps;
        std::printf("gap %5zu elements (%6zu bytes): %8.1f ns per step, %.2f ns per particle\n", gapElements,
                    gapElements * 24, ns, ns / n);
    }
}
