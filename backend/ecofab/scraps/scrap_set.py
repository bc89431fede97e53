"""A user's scrap set: the scraps (with where each came from), their colour bins and meta-bins."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace
from typing import Any, Literal, NotRequired, TypedDict

from .colours import bin_scraps
from .model import Scrap

__all__ = ["MAX_SCRAPS", "PhotoRecord", "PhotoSourceRecord", "ScrapSet", "ScrapSetEditError"]

#: scraps a set may hold (a quilter's whole stash photographed is a few hundred; the options search grows with it)
MAX_SCRAPS = 2000

ColourMode = Literal["dominant", "average"]


class PhotoSourceRecord(TypedDict):
    """Where in which photo a scrap was cut (pixels of the kept photo)."""

    #: the photo's blob id
    photo: str
    #: pixels per inch
    ppi: float
    #: the outline, [[x, y], …] px
    polygon: list[list[float]]
    #: the cut rectangle, [x, y, w, h] px
    rect_px: list[int]
    #: share of the outline's pixels that differ clearly from the background (1: stands out everywhere)
    confidence: NotRequired[float]


class PhotoRecord(TypedDict):
    """A photo the set's scraps were cut from: its size, its scale and how it was found, what to check."""

    #: its blob id
    id: str
    name: str
    width_px: int
    height_px: int
    pixels_per_inch: float
    #: the target's corners (TL, TR, BR, BL) in the kept photo, px
    square: list[list[float]]
    #: [x, y, w, h] px regions that may hold a scrap no outline covers
    uncertain: list[list[int]]
    found_pixels_per_inch: NotRequired[float]
    #: square, corners or given
    calibration: NotRequired[str]
    found_calibration: NotRequired[str]
    #: the target's [width, height], inches
    target_in: NotRequired[list[float]]
    rectified: NotRequired[bool]
    warnings: NotRequired[list[str]]


class ScrapSetEditError(ValueError):
    """An edit that would leave the set inconsistent (unknown scrap, a scrap in two bins …)."""


@dataclass
class ScrapSet:
    """A user's scrap set: its scraps, where each was cut from, colour bins and meta-bins, photos."""

    name: str
    scraps: list[Scrap] = field(default_factory=list)
    #: bin name -> scrap ids; every scrap is in at most one bin
    bins: dict[str, list[str]] = field(default_factory=dict)
    #: meta-bin name -> bin names (a named union of bins, for options across bins)
    meta_bins: dict[str, list[str]] = field(default_factory=dict)
    #: scrap id -> {"photo": blob id, "ppi": float, "polygon": [[x, y], ...]} for scraps cut from photos
    sources: dict[str, PhotoSourceRecord] = field(default_factory=dict)
    next_id: int = 0
    #: photos the set's scraps were cut from, in upload order: {"id": blob id, "name", "width_px", "height_px",
    #: "pixels_per_inch", "square", "uncertain"}, so a photo and its outlines reopen after a reload
    photos: list[PhotoRecord] = field(default_factory=list)
    #: scrap id -> how many times it was edited (absent: never). An edit names the count it was made for, so
    #: edits of two different scraps of one set never conflict while a stale edit of one scrap does
    scrap_versions: dict[str, int] = field(default_factory=dict)

    def scrap_version(self, scrap_id: str) -> int:
        return self.scrap_versions.get(scrap_id, 1)

    def photo(self, photo_id: str) -> PhotoRecord:
        for p in self.photos:
            if p["id"] == photo_id:
                return p
        raise ScrapSetEditError(f"the set has no photo {photo_id}")

    def add(self, scraps: list[Scrap], sources: list[PhotoSourceRecord | None] | None = None) -> list[Scrap]:
        """Add scraps, giving each a fresh id of this set; returns them as stored. At most MAX_SCRAPS in a set."""
        if len(self.scraps) + len(scraps) > MAX_SCRAPS:
            raise ScrapSetEditError(f"a scrap set holds at most {MAX_SCRAPS} scraps; it has {len(self.scraps)} and "
                                    f"this adds {len(scraps)}: start another set")
        added = []
        for k, s in enumerate(scraps):
            sid = f"s{self.next_id}"
            self.next_id += 1
            stored = replace(s, id=sid)
            self.scraps.append(stored)
            if sources and sources[k]:
                self.sources[sid] = sources[k]  # type: ignore[assignment]
            added.append(stored)
        return added

    def get(self, scrap_id: str) -> Scrap:
        for s in self.scraps:
            if s.id == scrap_id:
                return s
        raise ScrapSetEditError(f"the set has no scrap {scrap_id!r}")

    def replace_scrap(self, scrap: Scrap) -> None:
        self.get(scrap.id)
        self.scraps = [scrap if s.id == scrap.id else s for s in self.scraps]
        self.scrap_versions[scrap.id] = self.scrap_version(scrap.id) + 1

    def remove(self, scrap_id: str) -> None:
        self.get(scrap_id)
        self.scraps = [s for s in self.scraps if s.id != scrap_id]
        self.bins = {b: [i for i in ids if i != scrap_id] for b, ids in self.bins.items()}
        self.sources.pop(scrap_id, None)
        self.scrap_versions.pop(scrap_id, None)

    def auto_bin(self, criterion: str, colour_mode: ColourMode = "dominant", n_bins: int | None = None) -> None:
        """Replace the bins with a clustering of the scraps' colours (meta-bins naming lost bins are dropped)."""
        rgb = [getattr(s, f"{'dominant' if colour_mode == 'dominant' else 'avg'}_rgb") for s in self.scraps]
        labels, k = bin_scraps(rgb, criterion, n_bins)  # type: ignore[arg-type]
        self.bins = {f"bin {b + 1}": [s.id for s, lab in zip(self.scraps, labels, strict=True) if lab == b]
                     for b in range(k)}
        self.meta_bins = {m: [b for b in bs if b in self.bins] for m, bs in self.meta_bins.items()}

    def set_bins(self, bins: dict[str, list[str]], meta_bins: dict[str, list[str]] | None = None) -> None:
        """Replace bins and meta-bins after checking them (moves, renames, added and removed bins)."""
        known = {s.id for s in self.scraps}
        seen: dict[str, str] = {}
        for name, ids in bins.items():
            if not name.strip():
                raise ScrapSetEditError("a bin needs a name")
            for sid in ids:
                if sid not in known:
                    raise ScrapSetEditError(f"bin {name!r} names scrap {sid!r}, which is not in the set")
                if sid in seen:
                    raise ScrapSetEditError(f"scrap {sid!r} is in both {seen[sid]!r} and {name!r}")
                seen[sid] = name
        meta_bins = self.meta_bins if meta_bins is None else meta_bins
        for name, members in meta_bins.items():
            missing = [b for b in members if b not in bins]
            if missing:
                raise ScrapSetEditError(f"meta-bin {name!r} names unknown bin(s) {', '.join(missing)}")
            if name in bins:
                raise ScrapSetEditError(f"{name!r} is both a bin and a meta-bin")
        self.bins = {k: list(v) for k, v in bins.items()}
        self.meta_bins = {k: list(v) for k, v in meta_bins.items()}

    def session_bins(self) -> dict[str, list[str]]:
        """Bins and meta-bins flattened to scrap ids, as a packing session filters by them."""
        flat = {k: list(v) for k, v in self.bins.items()}
        for name, members in self.meta_bins.items():
            flat[name] = [sid for b in members for sid in self.bins.get(b, [])]
        return flat

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "scraps": [asdict(s) for s in self.scraps], "bins": self.bins,
                "meta_bins": self.meta_bins, "sources": self.sources, "next_id": self.next_id, "photos": self.photos,
                "scrap_versions": self.scrap_versions}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> ScrapSet:
        scraps = [Scrap(**{**s, "avg_rgb": tuple(s["avg_rgb"]), "dominant_rgb": tuple(s["dominant_rgb"])})
                  for s in d["scraps"]]
        return cls(name=d["name"], scraps=scraps, bins=d.get("bins", {}), meta_bins=d.get("meta_bins", {}),
                   sources=d.get("sources", {}), next_id=d.get("next_id", len(scraps)), photos=d.get("photos", []),
                   scrap_versions=d.get("scrap_versions", {}))
