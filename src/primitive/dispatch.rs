//! `molfocus::kinds`: the WGSL through which every pass reaches the primitives, written from
//! the registry ([`super::Kind`]) and the list of hooks below, which every kind answers where
//! its registration says ([`super::KindHooks`]). Each hook here calls the hook of the entry's kind: a
//! pipeline's shader defs ([`super::KindSet::defs`]) keep the kinds it draws, and the last of
//! them is called without a test, so that a pipeline of one kind (the per-kind draws of the
//! opaque passes, whose instance indices carry no kind) pays no dispatch at all. Types a kind
//! defines for itself (`Shape`, `Look`, `LensTest`) are carried as a struct with one field per
//! kind.

use super::{Kind, KindHooks, Library};
use std::fmt::Write;

/// The asset UUID `molfocus::kinds` is registered under.
pub const UUID: u128 = 0x5d7a2d7e_7a8f_4a57_9d0a_1b1c8b0c4a10;
/// Its file name (as the shader test and error messages know it).
pub const FILE: &str = "kinds.wgsl";

/// What a hook calls its kind with: an entry's primitive (the kind's function takes the index)
/// or a vertex (the kind's takes the vertex; its `entry` says the kind).
#[derive(Clone, Copy)]
enum Key {
    Entry,
    Vertex,
}

/// A function every kind defines: its name, what it dispatches on, its other parameters and
/// its return type.
struct Hook(&'static str, Key, &'static [(&'static str, &'static str)], &'static str);

/// Every pass's questions to a primitive: the sharp pass, coverage's cores and shells,
/// lens-mask's build (its quad, the lens points that may see it, whether a sample's ray does,
/// the colour of a fragment the pool had no room for), its occluders and its resolve (the
/// sphere its walk orders by, the shape and depth a sample's ray meets with the depth bias added
/// to it, its colour there).
const HOOKS: &[Hook] = &[
    Hook("sharp_vertex", Key::Entry, &[("vertex_index", "u32")], "ImpostorVertex"),
    Hook("sharp_fragment", Key::Vertex, &[], "ShadedFragment"),
    Hook("core_vertex", Key::Entry, &[("vertex_index", "u32")], "ImpostorVertex"),
    Hook("core_fragment", Key::Vertex, &[], "ShadedFragment"),
    Hook("shell_vertex", Key::Entry, &[("vertex_index", "u32")], "ImpostorVertex"),
    Hook("shell_fragment", Key::Vertex, &[], "ShadedFragment"),
    Hook("build_vertex", Key::Entry, &[("vertex_index", "u32"), ("jitter_per_depth", "f32")], "ImpostorVertex"),
    Hook("occluder_vertex", Key::Entry, &[("vertex_index", "u32")], "ImpostorVertex"),
    Hook("lens_box", Key::Vertex, &[("q", "vec3<f32>"), ("stray", "f32")], "vec4<f32>"),
    Hook("lens_test", Key::Vertex, &[("q", "vec3<f32>")], "LensTest"),
    Hook(
        "lens_sees",
        Key::Vertex,
        &[("test", "LensTest"), ("q_k", "vec3<f32>"), ("lens_point", "vec2<f32>"), ("jittered", "bool")],
        "bool",
    ),
    Hook("lost_colour", Key::Vertex, &[], "vec3<f32>"),
    Hook("ray_bound", Key::Entry, &[], "vec4<f32>"),
    Hook("ray_shape", Key::Entry, &[("bound", "vec4<f32>")], "Shape"),
    Hook("sample_depth", Key::Entry, &[("shape", "Shape"), ("origin", "vec3<f32>"), ("dir", "vec3<f32>")], "f32"),
    Hook("shape_bias", Key::Entry, &[("shape", "Shape")], "f32"),
    Hook("sample_look", Key::Entry, &[], "Look"),
    Hook(
        "sample_colour",
        Key::Entry,
        &[("look", "Look"), ("origin", "vec3<f32>"), ("dir", "vec3<f32>"), ("depth", "f32")],
        "vec3<f32>",
    ),
];

/// The types each kind defines for itself.
const KIND_TYPES: [&str; 3] = ["Shape", "Look", "LensTest"];

/// The source of `molfocus::kinds`.
pub fn source() -> String {
    let mut s = String::new();
    let kinds = Kind::ALL.map(|k| (k, k.info().name, k.def()));
    let hooks = |k: Kind| &k.info().hooks;
    // Writing to a String cannot fail.
    let _ = writeln!(s, "// Written by src/primitive/dispatch.rs from the kinds it registers.");
    let _ = writeln!(s, "#define_import_path molfocus::kinds\n");
    let _ =
        writeln!(s, "#import molfocus::primitives::{{ImpostorVertex, ShadedFragment, entry_kind, entry_primitive}}");
    for (kind, _, def) in &kinds {
        let _ = writeln!(s, "#ifdef {def}\n#import {}\n#endif", hooks(*kind).module);
    }
    for ty in KIND_TYPES {
        let _ = writeln!(s, "\nstruct {ty} {{");
        for (kind, name, def) in &kinds {
            let KindHooks { module, types, .. } = hooks(*kind);
            let _ = writeln!(s, "#ifdef {def}\n    {name}: {module}::{types}{ty},\n#endif");
        }
        let _ = writeln!(s, "}}");
    }
    for Hook(hook, key, params, returns) in HOOKS {
        let (first, first_arg, key_entry) = match key {
            Key::Entry => ("entry: u32", "entry_primitive(entry)", "entry"),
            Key::Vertex => ("in: ImpostorVertex", "in", "in.entry"),
        };
        let declared: String = params.iter().map(|(p, t)| format!(", {p}: {t}")).collect();
        let _ = writeln!(s, "\nfn {hook}({first}{declared}) -> {returns} {{");
        for (kind, name, def) in &kinds {
            let args: String = params
                .iter()
                .map(|(p, t)| if KIND_TYPES.contains(t) { format!(", {p}.{name}") } else { format!(", {p}") })
                .collect();
            let KindHooks { module, prefix, constants, .. } = hooks(*kind);
            let id = *kind as u32;
            let constants: String =
                constants.iter().map(|c| format!(", {}", c.replace("ID", &format!("{id}u")))).collect();
            let call = format!("{module}::{prefix}{hook}({first_arg}{args}{constants})");
            let body = if KIND_TYPES.contains(returns) {
                format!("var out: {returns};\n        out.{name} = {call};\n        return out;")
            } else {
                format!("return {call};")
            };
            let _ = writeln!(
                s,
                "#ifdef {def}\n#if LAST_KIND == {id}\n    {}\n#else\n    if entry_kind({key_entry}) == {id}u {{\n        {body}\n    }}\n#endif\n#endif",
                body.replace("\n    ", "\n")
            );
        }
        let _ = writeln!(s, "}}");
    }
    s
}

/// Every kind's libraries and what the segments share (Bevy composes them by their import
/// paths, in any order).
pub fn kind_libraries() -> impl Iterator<Item = &'static Library> {
    std::iter::once(&super::SEGMENT_LIBRARY).chain(Kind::ALL.into_iter().flat_map(|k| k.info().libraries))
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_hook_is_written_for_every_kind() {
        let source = super::source();
        for super::Hook(hook, ..) in super::HOOKS {
            for kind in super::Kind::ALL {
                let super::KindHooks { module, prefix, .. } = &kind.info().hooks;
                assert!(source.contains(&format!("{module}::{prefix}{hook}(")), "{} {hook}", kind.info().name);
            }
        }
    }
}
