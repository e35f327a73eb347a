"""Commands of the models themselves: models, modes, equations, params."""

from __future__ import annotations

import sys

from .common import dry_run, load_vehicle, print_json, refuse, show
from .options import refuse_unused
from .registry import flags


def register(command):
    command("models", "list the generated models", cmd_models)
    command("modes", "eigenvalues, frequencies, damping ratios and mode names at a speed",
            cmd_modes, "analysis speed! mode_sensitivity shapes")  # fmt: skip
    command("equations", "print the LaTeX equations of motion", cmd_equations, "model")
    command("params", "list a parameter set with units and sources, or (--template) what a "
            "model needs", cmd_params, "analysis template")  # fmt: skip


def cmd_models(args):
    from ..vehicle.listing import model_list, model_list_text

    if dry_run(args):
        return 0
    rows = model_list()
    return show(args, rows, model_list_text(rows))


def cmd_modes(args):
    from ..linear.derivatives import with_sensitivities
    from ..linear.modal import modes

    vehicle = load_vehicle(args)
    if dry_run(args):
        return 0
    result = modes(vehicle, args.speed)
    if args.sensitivity:
        result = with_sensitivities(vehicle, result)
    return show(args, result.as_dict(shapes=args.shapes), result.text(vehicle))


def cmd_equations(args):
    from ..vehicle.generated import load_model

    model = load_model(args.model, backend="numpy")
    if dry_run(args):
        return 0
    text = model.equations_latex()
    if args.json:
        return print_json({"model": model.name, "source_hash": model.meta.source_hash,
                           "format": "latex", "text": text})  # fmt: skip
    sys.stdout.write(text)


def cmd_params(args):
    from ..vehicle import listing
    from ..vehicle.generated import load_model
    from ..vehicle.parameters import bundled_sets, template

    model = load_model(args.model, backend=args.backend)
    needs_set = not args.params and model.meta.default_parameter_set not in bundled_sets()
    if args.template or needs_set:
        why = "with --template" if args.template else "without a parameter set (--params)"
        refuse_unused(args, flags("profiles amplitude conicity_method"), why)
    if args.template:
        refuse(
            args.params or args.overrides or args.scale,
            "--template prints what a model needs: it takes no --params, --set",
        )
        if dry_run(args):
            return 0
        if args.json:
            return print_json(listing.template_data(model))
        return sys.stdout.write(template(model.meta)) and None
    if needs_set:
        if dry_run(args):
            return 0
        found = listing.needed(model)
        return show(args, found, listing.needed_text(found))
    vehicle = load_vehicle(args)
    if dry_run(args):
        return 0
    found = listing.parameter_listing(vehicle)
    return show(args, found, listing.parameter_listing_text(vehicle, found))
