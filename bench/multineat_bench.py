"""Times PyPI MultiNEAT (0.12) on the champion's substrate, for bench/evolve-bench.ts.

usage: python3 bench/multineat_bench.py GENOME SUBSTRATE [--builds N] [--ticks N] [--dump FILE]
Prints one JSON object: build (decode) ms, tick us, link count. --dump FILE writes every link
[source, target, weight] and the 56 outputs of one tick, for comparison with Arachne's.

PyPI multineat 0.12 is a later MultiNEAT than the original's (b1aa1e7): for a CPPN without loops
it runs as many passes per query as the CPPN is deep instead of 8 (9 for the walker: 9,639
links), and the depth it uses is left uninitialised when a genome is loaded (often 0: no links).
Both go away for a CPPN with a loop, which gets the original's fixed 8 passes. So the genome is
loaded with one extra link, a zero-weight self-loop on its first hidden neuron: it adds +-0 to
that neuron's sum, which changes no value, and makes this MultiNEAT decode like the original.
"""
import json
import os
import re
import tempfile
import statistics
import sys
import time

import multineat as NEAT


def coords(text, key):
    m = re.search(r"^" + key + r" (\[.*\])$", text, re.M)
    if not m:
        raise SystemExit(f"{key} missing in substrate file")
    return [[float(v) for v in p.split(",")] for p in re.findall(r"\[([^\[\]]*)\]", m.group(1)[1:-1])]


def value(text, key):
    m = re.search(r"^" + key + r" (\S+)$", text, re.M)
    if not m:
        raise SystemExit(f"{key} missing in substrate file")
    return m.group(1)


def with_zero_loop(text):
    hidden = re.search(r"^Neuron (\d+) 3 ", text, re.M)
    if not hidden:
        raise SystemExit("the genome has no hidden neuron to carry the zero-weight loop")
    n = hidden.group(1)
    return text.replace("GenomeEnd", f"Link {n} {n} 999999 1 0.00000000\nGenomeEnd", 1)


def d2(points):
    out = NEAT.DoublesList2D()
    for p in points:
        v = NEAT.DoublesList()
        for x in p:
            v.append(x)
        out.append(v)
    return out


ACTIVATIONS = {0: NEAT.ActivationFunction.SIGNED_SIGMOID, 2: NEAT.ActivationFunction.TANH}


def main():
    args = sys.argv[1:]
    builds = int(args[args.index("--builds") + 1]) if "--builds" in args else 5
    ticks = int(args[args.index("--ticks") + 1]) if "--ticks" in args else 2000
    genome_path, substrate_path = args[0], args[1]
    text = open(substrate_path).read()
    s = NEAT.Substrate()
    s.m_input_coords = d2(coords(text, "m_input_coords"))
    s.m_hidden_coords = d2(coords(text, "m_hidden_coords"))
    s.m_output_coords = d2(coords(text, "m_output_coords"))
    for flag in ["input_hidden", "input_output", "hidden_hidden", "hidden_output",
                 "output_hidden", "output_output", "looped_hidden", "looped_output"]:
        setattr(s, f"m_allow_{flag}_links", value(text, f"m_allow_{flag}_links") == "1")
    s.m_hidden_nodes_activation = ACTIVATIONS[int(value(text, "m_hidden_nodes_activation"))]
    s.m_output_nodes_activation = ACTIVATIONS[int(value(text, "m_output_nodes_activation"))]
    s.m_max_weight_and_bias = float(value(text, "m_max_weight_and_bias"))
    s.m_leaky = False
    s.m_with_distance = False
    s.m_query_weights_only = False

    rng = NEAT.RNG()
    rng.Seed(0)
    looped = with_zero_loop(open(genome_path).read())
    with tempfile.NamedTemporaryFile("w", suffix=".genome", delete=False) as f:
        f.write(looped)
    genome = NEAT.Genome(f.name)
    os.unlink(f.name)
    net = None
    build_times = []
    for _ in range(builds):
        t0 = time.perf_counter()
        net = NEAT.NeuralNetwork()
        genome.BuildHyperNEATPhenotype(net, s, rng)
        build_times.append((time.perf_counter() - t0) * 1000)
    build_ms = statistics.median(build_times)

    inputs = NEAT.DoublesList()
    for i in range(56):
        inputs.append(((i % 7) / 7.0) - 0.4)
    rounds = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(ticks):
            net.Flush()
            net.Input(inputs)
            for _ in range(8):
                net.Activate()
            net.Output()
        rounds.append((time.perf_counter() - t0) * 1e6 / ticks)
    tick_us = statistics.median(rounds)
    # A pure-C++ tick is this minus pybind11's per-call overhead; measure that overhead too.
    t0 = time.perf_counter()
    for _ in range(ticks):
        net.NumInputs()
    call_us = (time.perf_counter() - t0) * 1e6 / ticks
    if "--dump" in args:
        net.Flush()
        net.Input(inputs)
        for _ in range(8):
            net.Activate()
        c = net.connections
        with open(args[args.index("--dump") + 1], "w") as f:
            json.dump({
                "links": [[c[i].source_neuron_idx, c[i].target_neuron_idx, c[i].weight] for i in range(len(c))],
                "inputs": list(inputs),
                "outputs": list(net.Output()),
            }, f)
    print(json.dumps({
        "multineat": getattr(NEAT, "__version__", "0.12"),
        "buildMs": build_ms,
        "tickUs": tick_us,
        "pythonCallUs": call_us,
        "callsPerTick": 11,
        "links": len(net.connections),
        "depth": genome.GetDepth(),
        "hasLoops": genome.HasLoops(),
    }))


if __name__ == "__main__":
    main()
