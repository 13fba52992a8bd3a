"""Observer scales: Beaufort (wind) and Douglas (sea state, a wave-height scale; MATH.md §Scales)."""

# Douglas degree → representative Hs (m): the middle of the degree's height band,
# 0 glassy 0 | 1 rippled 0–0.1 | 2 smooth 0.1–0.5 | 3 slight 0.5–1.25 | 4 moderate 1.25–2.5 |
# 5 rough 2.5–4 | 6 very rough 4–6 | 7 high 6–9 | 8 very high 9–14 | 9 phenomenal > 14 (16 chosen).
DOUGLAS_HS = (0.0, 0.05, 0.3, 0.875, 1.875, 3.25, 5.0, 7.5, 11.5, 16.0)


def beaufort_to_u10(beaufort: float) -> float:
    """U10 ≈ 0.836 B^1.5 m/s."""
    return 0.836 * beaufort**1.5


def douglas_to_hs(degree: int) -> float:
    return DOUGLAS_HS[degree]
