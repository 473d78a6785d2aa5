#!/usr/bin/env bash
# Fetches the LASA handwriting dataset (30 .mat files) from its public home into DIR, for use on
# your own machine (the dataset's terms forbid redistributing it; it is never part of roam):
#   scripts/fetch-lasa.sh ~/data/lasa && export ROAM_LASA_DIR=~/data/lasa
# Terms (copyright S. M. Khansari-Zadeh, LASA, EPFL): free for non-commercial academic use;
# cite Khansari-Zadeh & Billard, IEEE T-RO 27(5), 2011. Every file is checked against the
# SHA-256 sums below.
set -euo pipefail
dest=${1:?usage: scripts/fetch-lasa.sh DIR}
repo=https://github.com/epfl-lasa/icra19-lfd-tutorial-exercises.git
commit=8b6bf857ea1c02505c6cc0c9f8ac1668c570d697
path=exercise1_learning/ds-opt/datasets/lasaDataset_seds/Dataset

command -v git > /dev/null || { echo "fetch-lasa: needs git" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
git -C "$tmp" init -q
git -C "$tmp" remote add origin "$repo"
git -C "$tmp" sparse-checkout set "$path"
git -C "$tmp" fetch -q --depth 1 --filter=blob:none origin "$commit"
git -C "$tmp" checkout -q FETCH_HEAD

mkdir -p "$dest"
cp "$tmp/$path"/*.mat "$dest/"
( cd "$dest" && sha256sum -c --quiet ) <<'SUMS'
15c278073fd913e42aa4097e2d52eeba15d2e762b26805afcbe881da45561d9a  Angle.mat
3509fc2ce67a389364118f542a967d6d0390b49e77a9e20fc2aa611660e7b8a7  BendedLine.mat
c7c58ea6a1f085d0656449abedf84b1f6629b265b6ff2834147c2515557822f6  CShape.mat
0cc6e9261f7fcbd582be2bacf9b3c54ff13d0f75d010d336f28fd6a8858ff260  DoubleBendedLine.mat
4d6f5db564ae8d5351bf34dbb4f4e4523b3ba9b7045da41727e9bed5c18412d1  GShape.mat
2fbb9694c763fd3e4fb417e4330f94f30188501c5b8676e4829136ee4f5b1d3b  JShape.mat
408e1d42b69f4fd5560341771c87a0dd676aa743043ed3d0d40b94fe50a6900e  JShape_2.mat
b2c077bc277c2ba55bb9c764140ee0cdb0e62b23a5a0ab6b671d6564c916fd8d  Khamesh.mat
3aa960ed9241d4651c7e21240d63d616d215d889e08ce780fc7a5b1334474ce9  LShape.mat
4aaa8bc456607061f79c46363760d9a0bfd6a0d855d305c8f09728d805a7025d  Leaf_1.mat
d02e18252f10492728fdbe740c21983d12e2d55078ae831ae9f17c7fc4b57888  Leaf_2.mat
11f3c840454caac84e77832771906e33199bc8ee98b4118ede948d3d05a3e58c  Line.mat
dce6b607987fa35c32fd1d6c3ee69f055fbbc20111c5aa657d5768e39b92ac42  Multi_Models_1.mat
e9d119138ab631ceebf5b12703491b6a7cd764b57974e3f888e4aed420ae739a  Multi_Models_2.mat
377d9743cec818d7ee9100634c4e83ad0857004a4fe72fe2211cb57812652d0f  Multi_Models_3.mat
9c8fb39945c9e7613f3fc5f6cbc0ba1f66c8c4e22187cdea1d0e5d3efcaeb878  Multi_Models_4.mat
d84ac5c67c4e3e1910aeadd12e8f74a318aa3d0ce3de870fa04a735d624abe86  NShape.mat
19e9ef909f543e169d67657a2b00c165da070abcf7bf8ce546f5125a5e3f73cc  PShape.mat
dba00daa211c652089b099159828f29c444d7321aff24b2329c8d10399d10970  RShape.mat
1f0237c6b957d299ae896ce2a0647b837d4666f31a3cffa70d7bf1929776b756  Saeghe.mat
601eaecd1f593a33b8a72f8db933550e0e25b780336bb3438b5e9ce912186a26  Sharpc.mat
66d0b7d7d0c40c36414315904d0d8e2d728ea86dbe767a7b92151cf6c1002e1f  Sine.mat
d5b3bf22845a9156d8deaeb4ca906968afdfc11495c55dad01970fd72822d9ed  Snake.mat
69e48934686c01d890ad7e6c34e41bfa6acb58940fca28201913f06a99d45ea9  Spoon.mat
0787d897e6c99162bacc9ab4f147c4e612afa5e7d4bfb3e2a883e3b28b099881  Sshape.mat
2d99174cee769f4087fdfb1ae27d6340a8bb15ad31d315c8cee9a61e046c3f3b  Trapezoid.mat
5f73b81450b7968d9ea27439c431bceac04c10cf47bafad367c665820ca6da94  WShape.mat
da171cb8e4cd8b52fe794cab2827c6f87d595a5cd1954f009afd30750f4948c2  Worm.mat
03d37147ac3bda2d3631a3e415e78b34bc188c9d5032cfd18f19aeabc408a044  Zshape.mat
3f6b3f5543d6ec2a6c225fe164c3d69691154c7e0204109b7548cbdb871ef9fa  heee.mat
SUMS
echo "fetch-lasa: 30 files in $dest (checksums verified); export ROAM_LASA_DIR=$dest"
