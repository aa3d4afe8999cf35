"""Reference values for tests/core/rng.test.ts, computed outside the TypeScript code.

xoshiro128** as published by Blackman and Vigna (xoshiro128starstar.c), the seeding that
src/core/rng.ts documents (a golden-ratio counter through the murmur3 fmix32 finaliser, four
words), Rng.next's 53-bit double, and deriveSeed (FNV-1a over each part's four little-endian
bytes, then fmix32), reimplemented with Python integers. Run: python3 tests/core/rng-reference.py
"""
M = 0xffffffff
def rotl(x, k): return ((x << k) | (x >> (32 - k))) & M
class X:
    def __init__(self, s): self.s = list(s)
    def next(self):
        s = self.s
        result = (rotl((s[1] * 5) & M, 7) * 9) & M
        t = (s[1] << 9) & M
        s[2] ^= s[0]; s[3] ^= s[1]; s[1] ^= s[2]; s[0] ^= s[3]; s[2] ^= t; s[3] = rotl(s[3], 11)
        return result
def seed_state(seed):
    x = seed % 2**32
    out = []
    for _ in range(4):
        x = (x + 0x9e3779b9) & M
        z = x
        z = ((z ^ (z >> 16)) * 0x85ebca6b) & M
        z = ((z ^ (z >> 13)) * 0xc2b2ae35) & M
        out.append(z ^ (z >> 16))
    if not any(out): out[0] = 1
    return out
def next_double(g):
    hi = g.next() >> 5; lo = g.next() >> 6
    return (hi * 67108864 + lo) / 9007199254740992  # exact: a 53-bit integer over 2^53
def derive(*parts):
    h = 0x811c9dc5
    for p in parts:
        v = int(p) % 2**32  # Math.trunc then >>> 0 (ToUint32)
        for _ in range(4):
            h ^= v & 0xff; h = (h * 0x01000193) & M; v >>= 8
    h ^= h >> 16; h = (h * 0x85ebca6b) & M
    h ^= h >> 13; h = (h * 0xc2b2ae35) & M
    h ^= h >> 16
    return h
g = X([1, 2, 3, 4]); print('state1234', [g.next() for _ in range(10)], 'then state', g.s)
for seed in [0, 1, 42, 0xffffffff, 123456789]:
    st = seed_state(seed); g = X(st)
    print('seed', seed, st, [g.next() for _ in range(6)])
g = X(seed_state(7)); print('doubles7', [repr(next_double(g)) for _ in range(5)])
g = X(seed_state(7)); print('int7_10', [int(next_double(g) * 10) for _ in range(12)])
for parts in [(), (0,), (1,), (1, 2, 3), (7, 12, 3), (-1,), (0xffffffff,), (2**32 + 5,), (5,), (3.9,), (-3.9,), (-3,), (1, 2), (2, 1), (0, 0)]:
    print('derive', parts, derive(*parts))
g = X(seed_state(7)); print('uniform7', [repr(-2 + 5 * next_double(g)) for _ in range(3)])
