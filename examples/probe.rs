#[path = "../tests/common/mod.rs"]
mod common;
use ndbg::geom::Vec3;
fn main() {
    let a = common::load_path(&common::repo("meshes/flashlight/assembly.json"));
    let q = common::rotation(0);
    let r = common::rotated(&a, q);
    let (pa, pb) = (&r.parts[0].pieces[3], &r.parts[1].pieces[0]);
    let tol = r.tolerance(1e-6).length;
    let mut pts = vec![Vec3::ZERO];
    for b in &pb.vertices { for x in &pa.vertices { pts.push(*b - *x); } }
    println!("lib {:?}", ndbg::geom::blocking_cone(pa, pb, tol)); println!("piece a verts {} b verts {}", pa.vertices.len(), pb.vertices.len());
    let (v, t) = ndbg::geom::convex::convex_hull(&pts).unwrap();
    println!("hull verts {} tris {}", v.len(), t.len());
    for tr in &t {
        let [p, qq, rr] = tr.map(|i| v[i as usize]);
        let n = (qq - p).cross(rr - p);
        let nn = n.normalize();
        let h = (nn.dot(p) + nn.dot(qq) + nn.dot(rr)) / 3.0;
        if h <= tol { println!("h {h:e} n {:?} pts {:?}", q.inverse() * nn, [p, qq, rr].map(|x| q.inverse() * x)); }
    }
}
#[allow(dead_code)]
fn lib() {}
