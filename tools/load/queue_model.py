#!/usr/bin/python3
"""The queueing model behind docs/benchmarks.md's sizing figures ("Load and scale-out").

Reads an aquavis-load report made with --json-calls from a closed loop of ONE call in flight
against ONE worker (no queueing: each call's service time is done - sent - server_queued, the wire
included), and simulates a FIFO pool of c workers with a queue of q places fed by Poisson arrivals
at rho times the pool's capacity (c / mean service time), drawing service times from the measured
ones (with replacement). Prints, per (c, q, rho): the latency p50, p99, p99/p50 and the fraction
refused (arrivals finding c + q calls in the system).

  queue_model.py REPORT.json [SEED]

Assumptions (the sizing model): each worker has a core of its own, so a plan's service time does
not depend on how many others run (true for c <= cores, with the front end and the clients
elsewhere); arrivals are Poisson (many independent vehicles); the balancer spreads calls so that
the c workers act as one pool (a queue per replica behaves worse: see the text)."""
import heapq
import json
import random
import sys

report = json.load(open(sys.argv[1]))
rng = random.Random(int(sys.argv[2]) if len(sys.argv) > 2 else 1)
service = [c["done"] - c["sent"] - c["server_queued"] for c in report["calls"]
           if not c["warmup"] and c["code"] == 0]
mean_s = sum(service) / len(service)
service.sort()
print("service time from %d calls: mean %.1f ms, p50 %.1f ms, p99 %.1f ms\n" % (
    len(service), 1e3 * mean_s, 1e3 * service[len(service) // 2],
    1e3 * service[int(0.99 * len(service))]))


def simulate(c, q, rho, n=200000):
    rate = rho * c / mean_s
    free = [0.0] * c  # when each worker is next free (a min-heap)
    heapq.heapify(free)
    in_system = []  # completion times of admitted calls still in the system (a min-heap)
    t, lat, refused = 0.0, [], 0
    for _ in range(n):
        t += rng.expovariate(rate)
        while in_system and in_system[0] <= t:
            heapq.heappop(in_system)
        if len(in_system) >= c + q:
            refused += 1
            continue
        start = max(t, heapq.heappop(free))
        done = start + rng.choice(service)
        heapq.heappush(free, done)
        heapq.heappush(in_system, done)
        lat.append(done - t)
    lat.sort()
    p50, p99 = lat[len(lat) // 2], lat[int(0.99 * len(lat))]
    return p50, p99, refused / n


print("| workers c | queue q | load rho | p50 ms | p99 ms | p99 / p50 | refused |")
print("|---:|---:|---:|---:|---:|---:|---:|")
for c, qs in ((2, (4, 32)), (16, (32, 64)), (32, (64,))):
    for q in qs:
        for rho in (0.5, 0.6, 0.7, 0.8):
            p50, p99, ref = simulate(c, q, rho)
            print("| %d | %d | %.1f | %.0f | %.0f | %.2f | %.4f |" % (
                c, q, rho, 1e3 * p50, 1e3 * p99, p99 / p50, ref))
