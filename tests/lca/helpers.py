"""Shared test data for DeltaLCA: the fixture boards (gzip copies, see tests/fixtures/README.md)."""

from __future__ import annotations

import gzip
from functools import cache

from ecofab.lca.designs import parse_design
from ecofab.lca.factors import load_factors
from ecofab.lca.inventory import enrich, partial_lci
from tests.conftest import FIXTURES

PCB = FIXTURES / "pcb"
UNO_WIFI = "arduino_UNOWiFiREV2V4.0.brd"
MKR_FOX = "arduino_MKRFox1200V2.0.brd"
LEONARDO = "sabogalc_Arduino_Leonardo.kicad_pcb"
IOT = "arduino_IoT_temp_sensor.brd"
OLIMEX_A = "olimex_ESP32-C3-DevKit-Lipo_Rev_A.kicad_pcb"
PRO_MICRO = "sparkfun_Pro_Micro_v13.brd"


def board_bytes(name: str) -> bytes:
    return gzip.decompress((PCB / f"{name}.gz").read_bytes())


@cache
def _design_dict(name: str) -> dict:
    return parse_design(board_bytes(name), name).to_dict()


def design(name: str):
    from ecofab.lca.model import Design

    return Design.from_dict(_design_dict(name))


def lci(name: str, db=None):
    db = db or load_factors()
    return partial_lci(enrich(design(name), db), db)
