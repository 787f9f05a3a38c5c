"""The printed table of measured ratios shared by the claim tests (``pytest -s`` shows it)."""


class RatioTable:
    """Collects (claim, duration, quantity, ours, study) rows and prints them at module end."""

    def __init__(self, width: int = 50):
        self.width = width
        self.rows: list[tuple] = []

    def record(self, claim, duration, quantity, ours, study):
        self.rows.append((claim, duration, quantity, ours, study))
        print(f"{claim} ({duration:.0f} s) {quantity}: {ours:.4g} (study: {study})")
        return ours

    def dump(self):
        w = self.width
        print(f"\n claim  T (s)  {'quantity':<{w}s}  {'ours':<11s}  study")
        for claim, duration, quantity, ours, study in self.rows:
            print(f" {claim:<5s}  {duration:5.0f}  {quantity:<{w}s}  {ours:<11.4g}  {study}")
