"""Progress bar on a terminal: simulated time and real-time factor (tqdm), updated ~5 times a second."""
from __future__ import annotations



class Progress:
    def __init__(self, t_start: float, t_stop: float, enabled: bool):
        self.t_start = t_start
        self.bar = None
        self._next = 0.0
        if enabled:
            from tqdm import tqdm
            self.bar = tqdm(total=round(t_stop - t_start, 9), unit="s", desc="sim time",
                            bar_format="{desc} {n:.2f}/{total:.2f} s |{bar}| {elapsed}{postfix}")

    def update(self, t: float, wall: float, force: bool = False) -> None:
        if self.bar is None or (wall < self._next and not force):
            return
        self._next = wall + 0.2
        self.bar.n = round(t - self.t_start, 9)
        self.bar.set_postfix_str(f"RTF {((t - self.t_start) / wall if wall > 0 else 0):.1f}x")

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
