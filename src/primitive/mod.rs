//! What is drawn: the kinds of primitive every pass draws, each one folder holding all there is
//! to it (its GPU record, its WGSL ray cast and the passes' hooks, its ray hit for picking):
//! [`sphere`] (atoms, the cartoon's nodes), [`cylinder`] (bonds, the cartoon's tube) and
//! [`ribbon`] (the cartoon's helices, strands and arrow heads), the two segments sharing their
//! hooks (`segment.wgsl`) and their record ([`segment`]). [`Kind`] registers them; the primitive buffer holds them kind after kind
//! ([`PrimitiveLayout`]), the passes draw a kind's range with its own pipeline or the sorted
//! entries of every kind with one, and reach a kind's WGSL only through `molfocus::kinds`,
//! which [`dispatch`] writes from the registry: no pass names a kind. docs/architecture.md
//! lists what a new kind touches.

pub mod cylinder;
pub mod dispatch;
pub mod ribbon;
pub mod segment;
pub mod sphere;
pub mod surface;

/// A WGSL library under a fixed asset UUID, so that `#import` finds it: (UUID, file name,
/// source). The renderer registers them (`render::shaders`); this room is plain Rust.
pub type Library = (u128, &'static str, &'static str);

/// A shader def a pipeline hands its shaders: set, or a number.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ShaderDef {
    /// `#ifdef NAME`.
    Flag(String),
    /// `#{NAME}`, `#if NAME == value`.
    UInt(String, u32),
}

/// What the segment kinds share (`molfocus::segment`).
pub const SEGMENT_LIBRARY: Library =
    (0x5d7a2d7e_7a8f_4a57_9d0a_1b1c8b0c4a0a, "segment.wgsl", include_str!("segment.wgsl"));

/// A kind's registration: what the registry, the dispatch and the pipelines read of it.
pub struct KindInfo {
    /// Its word: the shader def `KIND_<NAME>` says a pipeline draws it, `KIND_<NAME>_ID` is
    /// its id.
    pub name: &'static str,
    /// Its WGSL libraries, each after those it imports.
    pub libraries: &'static [Library],
    /// Where its answers to the passes' hooks are ([`dispatch`]).
    pub hooks: KindHooks,
    /// Shader defs a pipeline that draws it needs besides its own (the vertex fields it shares
    /// with other kinds).
    pub defs: &'static [&'static str],
    /// Whether lens-mask's occluders draw it: its inscribed sphere is entered by every lens
    /// sample's ray where the whole lens sees it.
    pub occludes: bool,
}

/// Where a kind's hooks are: hook `h` is `<module>::<prefix>h`, taking the hook's arguments and
/// then `constants` (`ID` stands for the kind's id), and its own type `T` is
/// `<module>::<types>T`. A kind has a module of its own (the sphere's `molfocus::sphere_kind`);
/// kinds of one family share one and are told apart by the constants (the segments').
pub struct KindHooks {
    /// The WGSL module.
    pub module: &'static str,
    /// The prefix of the hooks' names.
    pub prefix: &'static str,
    /// The prefix of its types' names.
    pub types: &'static str,
    /// The constant arguments after each hook's own.
    pub constants: &'static [&'static str],
}

/// The registered kinds, in the primitive buffer's order; the discriminant is the id the
/// shaders read from an entry's top bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// [`sphere`].
    Sphere = 0,
    /// [`cylinder`].
    Cylinder = 1,
    /// [`ribbon`].
    Ribbon = 2,
    /// [`surface`].
    Surface = 3,
}

impl Kind {
    /// Every kind, in the buffer's order.
    pub const ALL: [Kind; 4] = [Kind::Sphere, Kind::Cylinder, Kind::Ribbon, Kind::Surface];
    /// How many there are.
    pub const COUNT: usize = Kind::ALL.len();
    /// The entries' top bits hold the kind ([`Kind::entry`]): room for eight kinds and
    /// 2^29 primitives (halos included).
    pub const SHIFT: u32 = 29;

    /// Its registration.
    pub fn info(self) -> &'static KindInfo {
        match self {
            Kind::Sphere => &sphere::KIND,
            Kind::Cylinder => &cylinder::KIND,
            Kind::Ribbon => &ribbon::KIND,
            Kind::Surface => &surface::KIND,
        }
    }

    /// An entry: primitive `index` tagged with its kind (`kind_entry` in shaders/primitives.wgsl).
    pub fn entry(self, index: u32) -> u32 {
        index | (self as u32) << Kind::SHIFT
    }

    fn def(self) -> String {
        format!("KIND_{}", self.info().name.to_uppercase())
    }
}

const _: () = assert!(Kind::COUNT <= 1 << (32 - Kind::SHIFT));

/// A set of kinds: those a pipeline draws (its shader defs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct KindSet(u8);

impl KindSet {
    /// One kind.
    pub fn only(kind: Kind) -> KindSet {
        KindSet(1 << kind as u8)
    }

    /// With `kind` too.
    pub fn with(self, kind: Kind) -> KindSet {
        KindSet(self.0 | 1 << kind as u8)
    }

    /// Whether it holds `kind`.
    pub fn contains(self, kind: Kind) -> bool {
        self.0 & 1 << kind as u8 != 0
    }

    /// Whether it holds none.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Its kinds, in the buffer's order.
    pub fn iter(self) -> impl Iterator<Item = Kind> {
        Kind::ALL.into_iter().filter(move |k| self.contains(*k))
    }

    /// Every non-empty set, for the shader test.
    #[cfg(test)]
    pub fn all_sets() -> impl Iterator<Item = KindSet> {
        (1..1u8 << Kind::COUNT).map(KindSet)
    }

    /// The shader defs of a pipeline that draws these kinds: each one's `KIND_<NAME>` and
    /// its own defs, and `LAST_KIND`, the last one's id, which `molfocus::kinds` calls without
    /// testing the entry (a pipeline of one kind tests nothing). Empty, the spheres'.
    pub fn defs(self) -> Vec<ShaderDef> {
        let set = if self.is_empty() { KindSet::only(Kind::Sphere) } else { self };
        let mut defs = Vec::new();
        for kind in set.iter() {
            defs.push(ShaderDef::Flag(kind.def()));
            for def in kind.info().defs {
                let def = ShaderDef::Flag((*def).into());
                if !defs.contains(&def) {
                    defs.push(def);
                }
            }
        }
        let last = set.iter().last().unwrap_or(Kind::Sphere);
        defs.push(ShaderDef::UInt("LAST_KIND".into(), last as u32));
        defs
    }
}

/// The shader defs every primitive pipeline gets: the entries' kind bits, every kind's id and
/// the kinds' constants.
pub fn kind_ids() -> Vec<ShaderDef> {
    let mut defs = vec![ShaderDef::UInt("KIND_SHIFT".into(), Kind::SHIFT)];
    defs.extend(Kind::ALL.map(|k| ShaderDef::UInt(format!("{}_ID", k.def()), k as u32)));
    defs.extend(surface::shader_defs());
    defs
}

/// Where each kind's primitives lie in the primitive buffer: kind after kind, in
/// [`Kind::ALL`]'s order. The one place that order is written down.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct PrimitiveLayout {
    /// Primitives of each kind.
    pub counts: [u32; Kind::COUNT],
}

impl PrimitiveLayout {
    /// The index of `kind`'s first primitive.
    pub fn first(&self, kind: Kind) -> u32 {
        self.counts[..kind as usize].iter().sum()
    }

    /// `kind`'s primitives.
    pub fn range(&self, kind: Kind) -> std::ops::Range<u32> {
        let first = self.first(kind);
        first..first + self.counts[kind as usize]
    }

    /// Every primitive.
    pub fn total(&self) -> u32 {
        self.counts.iter().sum()
    }

    /// The kinds it holds any of.
    pub fn kinds(&self) -> KindSet {
        Kind::ALL.into_iter().filter(|k| self.counts[*k as usize] > 0).fold(KindSet::default(), KindSet::with)
    }

    /// The kind of primitive `index` (< [`Self::total`]).
    pub fn kind_of(&self, index: u32) -> Kind {
        let mut end = 0;
        for kind in Kind::ALL {
            end += self.counts[kind as usize];
            if index < end {
                return kind;
            }
        }
        Kind::ALL[Kind::COUNT - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_layout_puts_each_kind_after_the_one_before() {
        let layout = PrimitiveLayout { counts: [3, 0, 2, 0] };
        assert_eq!(layout.range(Kind::Sphere), 0..3);
        assert_eq!(layout.range(Kind::Cylinder), 3..3);
        assert_eq!(layout.range(Kind::Ribbon), 3..5);
        assert_eq!(
            (0..5).map(|i| layout.kind_of(i)).collect::<Vec<_>>(),
            [Kind::Sphere, Kind::Sphere, Kind::Sphere, Kind::Ribbon, Kind::Ribbon]
        );
        assert_eq!(layout.kinds(), KindSet::only(Kind::Sphere).with(Kind::Ribbon));
        assert_eq!(Kind::Ribbon.entry(7) >> Kind::SHIFT, 2);
    }

    #[test]
    fn a_pipeline_of_one_kind_calls_it_without_a_test() {
        let defs = KindSet::only(Kind::Ribbon).defs();
        let flag = |name: &str| ShaderDef::Flag(name.into());
        assert!(defs.contains(&flag("KIND_RIBBON")) && defs.contains(&flag("SEGMENTS")));
        assert!(!defs.contains(&flag("KIND_SPHERE")));
        assert!(defs.contains(&ShaderDef::UInt("LAST_KIND".into(), Kind::Ribbon as u32)));
        let names: Vec<&str> = Kind::ALL.iter().map(|k| k.info().name).collect();
        assert_eq!(names, ["sphere", "cylinder", "ribbon", "surface"]);
    }
}
