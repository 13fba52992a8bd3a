import numpy as np
from hypothesis import given, strategies as st

from whitecap.random import philox4x32, wave_normals


def test_philox_matches_the_random123_known_answers():
    words = lambda ws: [int(w) for w in ws]  # noqa: E731
    assert words(philox4x32((0, 0, 0, 0), (0, 0))) == [0x6627E8D5, 0xE169C58D, 0xBC57AC4C, 0x9B00DBD8]
    assert words(philox4x32((0xFFFFFFFF,) * 4, (0xFFFFFFFF, 0xFFFFFFFF))) == [
        0x408F276D, 0x41C83B0E, 0xA20BC7C6, 0x6D5451FD]
    pi = (0x243F6A88, 0x85A308D3, 0x13198A2E, 0x03707344)
    assert words(philox4x32(pi, (0xA4093822, 0x299F31D0))) == [0xD16CFE09, 0x94FDCCEB, 0x5001E420, 0x24126EA1]


def test_normals_are_standard_and_uncorrelated():
    m, n = np.meshgrid(np.arange(-200, 200), np.arange(-200, 200))
    a, b = wave_normals(7, 0, m, n)
    samples = a.size
    for x in (a, b):
        assert abs(x.mean()) < 5 / np.sqrt(samples)
        assert abs(x.std() - 1) < 5 / np.sqrt(2 * samples)
    assert abs(np.corrcoef(a.ravel(), b.ravel())[0, 1]) < 5 / np.sqrt(samples)


@given(st.integers(0, 2**63 - 1), st.integers(0, 3), st.integers(-2048, 2047), st.integers(-2048, 2047))
def test_a_wave_vector_always_draws_the_same_numbers(seed, cascade, m, n):
    one = wave_normals(seed, cascade, np.array([m]), np.array([n]))
    block = wave_normals(seed, cascade, np.array([m, m + 1, m]), np.array([n, n, n]))
    assert one[0][0] == block[0][0] == block[0][2]
    assert one[1][0] == block[1][0]


def test_seeds_and_cascades_draw_independent_numbers():
    m, n = np.meshgrid(np.arange(64), np.arange(64))
    base = wave_normals(1, 0, m, n)[0]
    for other in (wave_normals(2, 0, m, n)[0], wave_normals(1, 1, m, n)[0]):
        assert abs(np.corrcoef(base.ravel(), other.ravel())[0, 1]) < 0.1
