"""Two-level full and fractional factorial designs from generators.

A 2^(k-p) design is a full 2^(k-p) factorial in the *base* factors (the first k-p
letters) plus p generated columns, each the product of base columns named by a
generator word: the default 2^(6-2) resolution IV design has E = ABC and F = BCD
(Montgomery, *Design and Analysis of Experiments*; NIST Dataplot DEXRES4), so its
defining relation is I = ABCE = BCDF = ADEF.

Rows are in standard (Yates) order: the first base factor changes fastest, as in
Minitab's and Design-Expert's "StdOrder" column.
"""

from __future__ import annotations

import itertools
import string
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import pandas as pd

from ..errors import PlugcalError

LETTERS = string.ascii_uppercase


def full_factorial_2level(k: int) -> np.ndarray:
    """Full 2^k factorial in coded units, Yates order (column 0 changes fastest).

    Returns
    -------
    ndarray, shape (2**k, k)
        Entries -1/+1 (float).
    """
    if k < 1:
        raise PlugcalError(f"a two-level factorial needs at least 1 factor, got {k}")
    runs = np.arange(2**k)
    # bit j of the run index is factor j: bit 0 (A) flips every run -> Yates order
    return np.array([[1.0 if (r >> j) & 1 else -1.0 for j in range(k)] for r in runs])


def _parse_word(word: str, allowed: str) -> tuple[int, frozenset]:
    """'-ABC' -> (-1, {'A','B','C'}); letters must be distinct and in ``allowed``."""
    w = word.strip().upper().replace("*", "")
    sign = 1
    if w.startswith(("-", "+")):
        sign = -1 if w[0] == "-" else 1
        w = w[1:]
    if not w or any(ch not in allowed for ch in w) or len(set(w)) != len(w):
        raise PlugcalError(f"generator {word!r}: must be distinct letters from {allowed}")
    return sign, frozenset(w)


def _word_str(sign: int, letters) -> str:
    body = "".join(sorted(letters)) or "I"
    return ("-" if sign < 0 else "") + body


@dataclass
class FractionalFactorial:
    """A two-level (fractional) factorial design in standard order.

    Attributes
    ----------
    names : list of str
        Factor names in column order (default letters A, B, ...).
    letters : list of str
        Design letters of the factors (A, B, ...), same order as ``names``.
    generators : dict
        Generated letter -> generator word over base letters, e.g. ``{"E": "ABC"}``.
    coded : pandas.DataFrame
        Columns ``StdOrder`` (1-based) and one coded (-1/+1) column per factor name.
    """

    names: list[str]
    letters: list[str]
    generators: dict[str, str]
    coded: pd.DataFrame = field(repr=False)

    @property
    def n_runs(self) -> int:
        return len(self.coded)

    @property
    def n_factors(self) -> int:
        return len(self.names)

    def defining_words(self) -> list[tuple[int, frozenset]]:
        """Defining words I = w_1 = w_2 = w_1 w_2 = ... as (sign, letter set), I excluded."""
        gens = []
        for letter, word in self.generators.items():
            sign, base = _parse_word(word, LETTERS[: self.n_factors])
            # I = sign * word * letter (letter = sign * word)
            gens.append((sign, base ^ {letter}))
        words = []
        for r in range(1, len(gens) + 1):
            for combo in itertools.combinations(gens, r):
                sign, letters = 1, frozenset()
                for s, w in combo:
                    sign *= s
                    letters = letters ^ w  # squared letters cancel
                words.append((sign, letters))
        return sorted(words, key=lambda sw: (len(sw[1]), sorted(sw[1])))

    def defining_relation(self) -> str:
        """The complete defining relation, e.g. ``"I = ABCE = BCDF = ADEF"``."""
        return " = ".join(["I"] + [_word_str(s, w) for s, w in self.defining_words()])

    @property
    def resolution(self) -> int | None:
        """Length of the shortest defining word (None for a full factorial)."""
        words = self.defining_words()
        return min(len(w) for _, w in words) if words else None

    def aliases(self, effect: str, max_order: int | None = None) -> list[str]:
        """Aliases of ``effect`` (letters, e.g. ``"AB"``), optionally up to ``max_order`` letters."""
        sign0, eff = _parse_word(effect, LETTERS[: self.n_factors])
        out = []
        for s, w in self.defining_words():
            alias = eff ^ w
            if max_order is None or len(alias) <= max_order:
                out.append(_word_str(s * sign0, alias))
        return sorted(out, key=lambda a: (len(a.lstrip("-")), a.lstrip("-")))

    def alias_structure(self, max_order: int = 2, alias_order: int | None = 3) -> dict[str, list[str]]:
        """Alias chains of every effect up to ``max_order`` letters.

        Each effect appears once: an effect already listed as an alias of an earlier one
        is skipped (as in Minitab's "Alias Structure"). Aliases longer than
        ``alias_order`` letters are dropped from the display (None keeps all).
        """
        seen: set[frozenset] = set()
        chains: dict[str, list[str]] = {}
        letters = LETTERS[: self.n_factors]
        words = self.defining_words()
        for order in range(1, max_order + 1):
            for combo in itertools.combinations(letters, order):
                eff = frozenset(combo)
                if eff in seen:
                    continue
                seen.add(eff)
                chain = []
                for s, w in words:
                    alias = eff ^ w
                    if len(alias) <= max_order:
                        seen.add(alias)
                    if alias_order is None or len(alias) <= alias_order:
                        chain.append(_word_str(s, alias))
                chains["".join(combo)] = sorted(chain, key=lambda a: (len(a.lstrip("-")), a.lstrip("-")))
        return chains

    def contrast_chains(self) -> list[list[str]]:
        """The n - 1 estimable contrasts of the design, each as its complete alias chain.

        One chain per non-empty product of the *base* letters (the 2^(k-p) - 1 columns of the
        full factorial in the base factors), with every word aliased with it: the product
        times each defining word. Words in a chain are shortest first (then alphabetical);
        chains are ordered by their shortest word. For E = ABC, F = BCD (I = ABCE = BCDF =
        ADEF) the chain of AD is ``["AD", "EF", "ABCF", "BCDE"]``: these effects share one
        column of the design and cannot be told apart. A sign ``-`` means the word's column
        is the negative of the chain's column (the other fraction).
        """
        base = [ch for ch in self.letters if ch not in self.generators]
        words = self.defining_words()
        chains = []
        for r in range(1, len(base) + 1):
            for combo in itertools.combinations(base, r):
                eff = frozenset(combo)
                chain = [(1, eff)] + [(s, eff ^ w) for s, w in words]
                chain.sort(key=lambda sw: (len(sw[1]), sorted(sw[1])))
                chains.append((tuple(combo), chain))
        chains.sort(key=lambda c: (len(c[1][0][1]), sorted(c[1][0][1])))
        return [[_word_str(s, w) for s, w in chain] for _, chain in chains]

    def contrast_columns(self, coded: pd.DataFrame) -> pd.DataFrame:
        """The columns of :meth:`contrast_chains` for the runs of ``coded`` (one coded -1/+1
        column per factor name, any run order): column j is the product of the base factors
        of chain j, times the sign that makes it the column of the chain's first word."""
        base = [ch for ch in self.letters if ch not in self.generators]
        name_of = dict(zip(self.letters, self.names))
        out = {}
        for chain in self.contrast_chains():
            first = chain[0]
            sign = -1.0 if first.startswith("-") else 1.0
            # the base-letter product of this chain: the chain word over base letters only
            base_word = next(w.lstrip("-") for w in chain if set(w.lstrip("-")) <= set(base))
            w_sign = -1.0 if next(w for w in chain if w.lstrip("-") == base_word).startswith("-") else 1.0
            col = np.prod([coded[name_of[ch]].to_numpy(float) for ch in base_word], axis=0)
            out[first.lstrip("-")] = sign * w_sign * col
        return pd.DataFrame(out, index=coded.index)

    def chain_in_names(self, chain: Sequence[str], sep: str = "·") -> str:
        """An alias chain written in the factor names: ``["AF", "DE"]`` -> ``"X1·X6 = X4·X5"``."""
        name_of = dict(zip(self.letters, self.names))
        return " = ".join(("-" if w.startswith("-") else "") + sep.join(name_of[ch] for ch in w.lstrip("-"))
                          for w in chain)

    def natural(self, levels) -> pd.DataFrame:
        """The design in natural units given :class:`~plugcal.doe.coding.FactorLevels`."""
        return levels.frame_to_natural(self.coded)

    def to_dict(self) -> dict:
        return {
            "names": self.names,
            "letters": self.letters,
            "generators": self.generators,
            "defining_relation": self.defining_relation(),
            "resolution": self.resolution,
            "alias_structure": self.alias_structure(),
            "runs": self.coded.to_dict(orient="records"),
        }


def fractional_factorial(
    n_factors: int = 6,
    generators: Sequence[str] = ("ABC", "BCD"),
    names: Sequence[str] | None = None,
) -> FractionalFactorial:
    """Two-level fractional factorial 2^(k-p) from generator words, standard order.

    Parameters
    ----------
    n_factors : int
        k, the total number of factors (default 6).
    generators : sequence of str
        p words over the k-p base letters, one per generated factor, in order; a
        leading ``-`` selects the other fraction (e.g. ``"-ABC"``). ``()`` gives the
        full factorial. Default: E = ABC, F = BCD (2^(6-2), resolution IV).
    names : sequence of str, optional
        Column names for the factors (default the letters A, B, ...).

    Returns
    -------
    FractionalFactorial
    """
    k = int(n_factors)
    p = len(generators)
    if k < 1 or k > len(LETTERS):
        raise PlugcalError(f"n_factors must be 1..26, got {n_factors}")
    if p >= k:
        raise PlugcalError(f"{p} generators for {k} factors leaves no base factors")
    base = k - p
    letters = list(LETTERS[:k])
    names = list(names) if names is not None else letters
    if len(names) != k or len(set(names)) != k:
        raise PlugcalError(f"names must be {k} distinct strings, got {list(names)}")
    x = full_factorial_2level(base)
    cols = [x[:, j] for j in range(base)]
    gen_map = {}
    for i, word in enumerate(generators):
        sign, used = _parse_word(word, LETTERS[:base])
        if len(used) < 2:
            raise PlugcalError(f"generator {word!r} must use at least two base factors")
        col = sign * np.prod([x[:, LETTERS.index(ch)] for ch in used], axis=0)
        cols.append(col)
        gen_map[letters[base + i]] = _word_str(sign, used)
    frame = pd.DataFrame(np.column_stack(cols), columns=names)
    frame.insert(0, "StdOrder", np.arange(1, len(frame) + 1))
    design = FractionalFactorial(names=names, letters=letters, generators=gen_map, coded=frame)
    # two generators with the same letters would give two identical (or opposite) columns
    if len({g.lstrip("-") for g in gen_map.values()}) < p:
        raise PlugcalError(f"generators {list(generators)} produce duplicate columns")
    return design


def check_defining_relation(coded, words: Sequence[str], names: Sequence[str] | None = None) -> dict[str, bool]:
    """Check that each defining word is the identity column of a run table.

    Parameters
    ----------
    coded : DataFrame or array, shape (n_runs, k)
        Coded (-1/+1) runs, in any run order.
    words : sequence of str
        Words such as ``"ABCE"`` (``"-ABCE"`` for the other fraction); letter j means
        column j.
    names : sequence of str, optional
        Factor columns to use when ``coded`` is a DataFrame (default: all columns).

    Returns
    -------
    dict
        word -> True if the product of its columns equals the word's sign in every row.
    """
    if isinstance(coded, pd.DataFrame):
        arr = coded[list(names) if names is not None else list(coded.columns)].to_numpy(float)
    else:
        arr = np.asarray(coded, float)
    k = arr.shape[1]
    out = {}
    for word in words:
        sign, letters = _parse_word(word, LETTERS[:k])
        prod = np.prod([arr[:, LETTERS.index(ch)] for ch in letters], axis=0)
        out[word] = bool(np.allclose(prod, sign))
    return out
