"""What the models and their parameter sets hold, as data and as text (railsym models,
params): the generated models, a set's values with their sources, what a set must give."""

from __future__ import annotations

from ..errors import GeneratedCodeError
from .generated import available_models, load_model
from .parameters import template_values


def model_list() -> list[dict]:
    """Every generated model: its name, title and coordinates; a stale one says why."""
    rows = []
    for name in available_models():
        try:
            model = load_model(name)
        except GeneratedCodeError as exc:  # one stale model does not hide the others
            rows.append({"name": name, "title": None, "coordinates": None, "problem": str(exc)})
            continue
        rows.append({"name": name, "title": model.title, "coordinates": len(model.coordinates),
                     "default_parameter_set": model.meta.default_parameter_set})  # fmt: skip
    return rows


def model_list_text(rows) -> str:
    return "\n".join(
        f"{r['name']:<22}  --  STALE OR BROKEN: {r['problem']}" if r.get("problem")
        else f"{r['name']:<22} {r['coordinates']:>3} DoF  {r['title']}"
        for r in rows
    )  # fmt: skip


def parameter_listing(vehicle) -> dict:
    """The vehicle's parameter set: each value with its unit, basis, source and meaning."""
    params = vehicle.params
    specs = {p.name: p for p in vehicle.model.parameter_specs}
    rows = [{"name": v.name, "value": v.value, "unit": v.unit, "basis": v.basis,
             "confidence": v.confidence, "source": v.source,
             "description": specs[v.name].description, "symbol": specs[v.name].symbol}
            for v in params.values.values()]  # fmt: skip
    return {"model": vehicle.name, "parameter_set": params.name, "title": params.title,
            "parameters": rows, "references": params.references}  # fmt: skip


def parameter_listing_text(vehicle, listing) -> str:
    params = vehicle.params
    lines = [f"{params.title or params.name} (model {vehicle.name}, {params.path})"]
    lines += [f"{r['name']:<44} {r['value']:>12.6g} {r['unit']:<8} {r['basis']:<10} "
              f"{r['source'][:90]}" for r in listing["parameters"]]  # fmt: skip
    return "\n".join(lines)


def needed(model) -> dict:
    """A model without a parameter set yet: what a set must give, with units."""
    rows = [{"name": p.name, "unit": p.unit, "kind": p.kind, "description": p.description}
            for p in model.parameter_specs]  # fmt: skip
    return {"model": model.name, "parameter_set": None, "needed": rows}


def needed_text(listing) -> str:
    name = listing["model"]
    lines = [f"model {name} has no parameter set yet; a set must give these ('railsym params "
             f"--model {name} --template' writes a skeleton):"]  # fmt: skip
    lines += [f"{p['name']:<44} {p['unit']:<10} {p['description']}" for p in listing["needed"]]
    return "\n".join(lines)


def template_data(model) -> dict:
    """The parameter-set skeleton (parameters.template) as data."""
    values = template_values(model.meta)
    return {
        "set": {"name": f"{model.name}_set", "model": model.name, "title": ""},
        "parameters": {p.name: {"value": value, "unit": p.unit, "basis": basis, "source": source,
                                "description": p.description}
                       for p, value, basis, source in values},
    }  # fmt: skip
