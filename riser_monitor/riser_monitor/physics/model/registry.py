"""Registries of named implementations (dedalus ``timesteppers.py`` ``@add_scheme`` style)."""
from __future__ import annotations


def registrar(table: dict):
    """A class decorator factory: ``@register("name")`` sets ``cls.name`` and files the class
    in ``table`` under that name (schemes chosen by name, not by an if/else chain)."""
    def register(name: str):
        def deco(cls):
            cls.name = name
            table[name] = cls
            return cls
        return deco
    return register
